#pragma once
// ROS 2 message definitions (.msg text) from the IDL our types are generated from, so that
// a bag names and describes every type as rosbag2 does: the schema of a channel is the
// type's .msg text followed by each type it depends on ("ros2msg" in MCAP's registry).
//
// The IDL read is the subset rosidl writes and interfaces/ holds: modules, structs,
// `<Name>_Constants` modules of consts, typedefs of fixed arrays, sequences and strings
// (bounded or not), #include lines and comments. Anything else is an error naming the
// file and line.
#include <map>
#include <string>
#include <vector>

namespace follow::bag {

struct MsgField {
  std::string type;  ///< as a .msg writes it: "float64", "std_msgs/Header", "uint8[]", "float64[36]"
  std::string name;
  std::string base;  ///< the element type without array suffix, a nested type as "pkg/msg/Name"
  bool nested = false;
};

struct MsgType {
  std::string ros_name;               ///< "sensor_msgs/msg/Image"
  std::vector<std::string> constants;  ///< "uint8 RUNNING=0"
  std::vector<MsgField> fields;
};

/// Every struct of a set of IDL files, by ROS name.
class MessageDefinitions {
 public:
  /// Parses `files` (file name, for errors -> IDL text); throws std::runtime_error
  /// "FILE:LINE: what" on anything outside the subset.
  explicit MessageDefinitions(const std::map<std::string, std::string>& files);
  /// The IDL of follow_interfaces, built into this library.
  static const MessageDefinitions& interfaces();

  bool has(const std::string& ros_name) const { return types_.count(ros_name) != 0; }
  /// Throws std::out_of_range naming the type when it is not known.
  const MsgType& type(const std::string& ros_name) const;
  /// The .msg text of one type: constants, then fields, one per line.
  std::string msg_text(const std::string& ros_name) const;
  /// What rosbag2 stores as the schema of a topic of this type: its .msg text, then for
  /// every type it depends on (depth first, each once) a line of 80 '=', "MSG: pkg/Name"
  /// and that type's .msg text.
  std::string schema(const std::string& ros_name) const;
  /// True when the type's first member is a std_msgs/Header or a builtin_interfaces/Time:
  /// its CDR then holds that stamp (sec, nanosec) right after the 4-byte encapsulation.
  bool starts_with_stamp(const std::string& ros_name) const;

 private:
  std::map<std::string, MsgType> types_;
};

}  // namespace follow::bag

#pragma once
// The thin transport layer of every node: one DDS participant, and typed writers and
// readers on ROS 2 topics. No listeners: readers are polled or waited on by the node's
// own loop, so no application work ever runs on a middleware thread.
#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include "follow_dds/errors.hpp"
#include "follow_dds/qos.hpp"

namespace follow::dds {

using Duration = std::chrono::duration<double>;

/// How the participant talks to peers.
enum class TransportProfile {
  /// Shared memory with a segment sized for camera frames, plus UDPv4; discovery by
  /// multicast and by unicast to this host, as ROS 2 nodes do.
  kDefault,
  /// UDPv4 only (containers without a shared IPC namespace, peers that cannot map SHM).
  kUdpOnly,
  /// Whatever the XML profile in FASTRTPS_DEFAULT_PROFILES_FILE says, untouched.
  kXml,
};

struct ParticipantOptions {
  /// Participant name, shown by DDS tools.
  std::string name = "follow_node";
  /// Domain id; when unset, ROS_DOMAIN_ID or 0.
  std::optional<int> domain_id;
  /// ROS namespace for relative topic names ("/env3"); "/" for none.
  std::string ros_namespace = "/";
  TransportProfile transport = TransportProfile::kDefault;
  /// Keep traffic on 127.0.0.1; when unset, ROS_LOCALHOST_ONLY=1 decides.
  std::optional<bool> localhost_only;
  /// Shared-memory segment: room for several 640x480 rgb8 frames in flight.
  std::uint32_t shm_segment_bytes = 8u * 1024u * 1024u;
  /// Messages the shared-memory port this participant listens on holds before a sender's
  /// are dropped (and, if reliable, sent again from the writer's history): Fast DDS's 512.
  std::uint32_t shm_port_queue = 512;
  /// Participant ids probed on this host for unicast discovery (Fast DDS default is 4).
  std::uint32_t max_local_participants = 64;
  /// Discovery lease: peers forget this participant this long after it died; it announces
  /// itself five times a lease.
  double lease_seconds = 5.0;
  /// Topic remappings, as ROS 2's `-r FROM:=TO`: a topic whose fully qualified name is a
  /// key goes to its value instead (both fully qualified; see parse_remap).
  std::map<std::string, std::string> remaps;
  /// Announce this participant as one ROS 2 node, `name` in `ros_namespace`, with its
  /// readers and writers on `ros_discovery_info`, for `ros2 node list` (graph_info.hpp).
  bool ros_graph = true;
  /// DDS-Security as the ROS_SECURITY_* variables ask (security.hpp); false: never.
  bool security_from_environment = true;
};

/// "FROM:=TO" into a remapping of fully qualified names, relative names resolved under
/// `ns`; throws ConfigError (no ":=") or InvalidName naming the text.
std::pair<std::string, std::string> parse_remap(std::string_view text, std::string_view ns);

/// The transport profile named `text` ("default", "udp", "xml"); throws ConfigError.
TransportProfile parse_transport_profile(std::string_view text);

class Participant;

namespace detail {
/// Blocks until `count()` reaches `want` or the timeout passes; throws TimeoutError
/// with a message naming the topic, its type and the kind of peer awaited.
void wait_until_matched(const std::function<int()>& count, int want, Duration timeout,
                        const std::string& topic, const std::string& type, const char* peer);
}  // namespace detail

namespace detail {
/// What a writer and a reader share: the entity, the publisher or subscriber that owns it
/// (and deletes it), and the names. Move-only.
template <class Owner, class Entity>
class Endpoint {
 public:
  Endpoint(Endpoint&& other) noexcept { swap(other); }
  Endpoint& operator=(Endpoint&& other) noexcept {
    swap(other);
    return *this;
  }
  Endpoint(const Endpoint&) = delete;
  Endpoint& operator=(const Endpoint&) = delete;
  ~Endpoint() {
    if (entity_ != nullptr) destroy(owner_, entity_);
  }
  const std::string& topic() const { return topic_; }
  const std::string& type_name() const { return type_; }

 protected:
  using ReturnCode = eprosima::fastrtps::types::ReturnCode_t;
  Endpoint(Owner* owner, Entity* entity, std::string topic, std::string type)
      : owner_(owner), entity_(entity), topic_(std::move(topic)), type_(std::move(type)) {}
  Owner* owner_ = nullptr;
  Entity* entity_ = nullptr;

 private:
  static void destroy(eprosima::fastdds::dds::Publisher* p, eprosima::fastdds::dds::DataWriter* w) {
    p->delete_datawriter(w);
  }
  static void destroy(eprosima::fastdds::dds::Subscriber* s, eprosima::fastdds::dds::DataReader* r) {
    s->delete_datareader(r);
  }
  void swap(Endpoint& other) noexcept {
    std::swap(owner_, other.owner_);
    std::swap(entity_, other.entity_);
    std::swap(topic_, other.topic_);
    std::swap(type_, other.type_);
  }
  std::string topic_;
  std::string type_;
};
}  // namespace detail

/// A typed writer on one ROS topic. Move-only; must not outlive its Participant.
template <class PubSubType>
class Writer : public detail::Endpoint<eprosima::fastdds::dds::Publisher, eprosima::fastdds::dds::DataWriter> {
 public:
  using Message = typename PubSubType::type;

  /// Publishes one sample; false if the middleware refused it (e.g. history full).
  bool write(const Message& message) { return entity_->write(const_cast<Message*>(&message)); }
  /// Number of readers matched now.
  int matched() const {
    eprosima::fastdds::dds::PublicationMatchedStatus status;
    entity_->get_publication_matched_status(status);
    return status.current_count;
  }
  /// Waits until at least `count` readers match; throws TimeoutError naming the topic.
  void wait_for_matched(int count, Duration timeout) const {
    detail::wait_until_matched([this] { return matched(); }, count, timeout, topic(), type_name(), "subscriber");
  }
  /// Waits until every matched reliable reader acknowledged what was written.
  bool wait_for_acknowledgments(Duration timeout) {
    return entity_->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(timeout.count())) ==
           ReturnCode::RETCODE_OK;
  }

 private:
  friend class Participant;
  using Endpoint::Endpoint;
};

/// A typed reader on one ROS topic. Move-only; must not outlive its Participant.
template <class PubSubType>
class Reader : public detail::Endpoint<eprosima::fastdds::dds::Subscriber, eprosima::fastdds::dds::DataReader> {
 public:
  using Message = typename PubSubType::type;

  /// Takes the oldest unread sample into `out`; false when none is waiting.
  /// Samples that carry no data (a writer went away) are skipped.
  bool take(Message& out) {
    eprosima::fastdds::dds::SampleInfo info;
    while (entity_->take_next_sample(&out, &info) == ReturnCode::RETCODE_OK) {
      if (info.valid_data) return true;
    }
    return false;
  }
  /// Waits up to `timeout` for an unread sample; true when one is there.
  bool wait_for_data(Duration timeout) {
    return entity_->wait_for_unread_message(eprosima::fastrtps::Duration_t(timeout.count()));
  }
  /// Number of writers matched now.
  int matched() const {
    eprosima::fastdds::dds::SubscriptionMatchedStatus status;
    entity_->get_subscription_matched_status(status);
    return status.current_count;
  }
  /// Waits until at least `count` writers match; throws TimeoutError naming the topic.
  void wait_for_matched(int count, Duration timeout) const {
    detail::wait_until_matched([this] { return matched(); }, count, timeout, topic(), type_name(), "publisher");
  }
  /// Triggers when data is available, for a Waiter.
  eprosima::fastdds::dds::StatusCondition& data_condition() {
    auto& condition = entity_->get_statuscondition();
    condition.set_enabled_statuses(eprosima::fastdds::dds::StatusMask::data_available());
    return condition;
  }

 private:
  friend class Participant;
  using Endpoint::Endpoint;
};

/// One reader or writer of a participant and its matched peers now.
struct EndpointMatch {
  std::string topic;  ///< ROS name, e.g. /env0/odom
  std::string type;   ///< DDS type name
  bool writer = false;
  int matched = 0;
};

/// One DDS domain participant with a publisher and a subscriber. Entity creation
/// failures throw DdsError (or ConfigError / InvalidName for bad settings and names).
class Participant {
 public:
  explicit Participant(const ParticipantOptions& options = {});
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  int domain_id() const { return domain_id_; }
  const std::string& ros_namespace() const { return namespace_; }
  eprosima::fastdds::dds::DomainParticipant* native() { return participant_; }
  /// Every reader and writer made through this participant, with its matched count now.
  std::vector<EndpointMatch> endpoints() const;

  /// A writer on ROS topic `name` (relative names go under the participant's namespace).
  template <class PubSubType>
  Writer<PubSubType> make_writer(std::string_view name, QosPreset preset, int depth = 0) {
    return make_writer<PubSubType>(name, writer_qos(preset, depth), to_string(preset));
  }
  /// A writer with QoS of the caller's own (start from writer_qos() and adjust).
  template <class PubSubType>
  Writer<PubSubType> make_writer(std::string_view name, const eprosima::fastdds::dds::DataWriterQos& qos,
                                 const char* qos_label = "custom") {
    auto* topic = topic_for(name, eprosima::fastdds::dds::TypeSupport(new PubSubType()));
    auto* writer = publisher_->create_datawriter(topic, qos);
    if (writer == nullptr) throw DdsError(creation_failure("writer", topic, qos_label));
    announce();
    return Writer<PubSubType>(publisher_, writer, topic->get_name(), topic->get_type_name());
  }

  /// A reader on ROS topic `name` (relative names go under the participant's namespace).
  template <class PubSubType>
  Reader<PubSubType> make_reader(std::string_view name, QosPreset preset, int depth = 0) {
    return make_reader<PubSubType>(name, reader_qos(preset, depth), to_string(preset));
  }
  /// A reader with QoS of the caller's own (start from reader_qos() and adjust).
  template <class PubSubType>
  Reader<PubSubType> make_reader(std::string_view name, const eprosima::fastdds::dds::DataReaderQos& qos,
                                 const char* qos_label = "custom") {
    auto* topic = topic_for(name, eprosima::fastdds::dds::TypeSupport(new PubSubType()));
    auto* reader = subscriber_->create_datareader(topic, qos);
    if (reader == nullptr) throw DdsError(creation_failure("reader", topic, qos_label));
    announce();
    return Reader<PubSubType>(subscriber_, reader, topic->get_name(), topic->get_type_name());
  }

 private:
  eprosima::fastdds::dds::Topic* topic_for(std::string_view ros_name,
                                           eprosima::fastdds::dds::TypeSupport type);
  static std::string creation_failure(const char* what, const eprosima::fastdds::dds::Topic* topic,
                                      const char* qos_label);
  /// Publishes this participant's node and its readers and writers on ros_discovery_info.
  void announce();

  int domain_id_ = 0;
  std::string namespace_;
  std::map<std::string, std::string> remaps_;
  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
  eprosima::fastdds::dds::Publisher* publisher_ = nullptr;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
  std::map<std::string, eprosima::fastdds::dds::Topic*, std::less<>> topics_;
  std::string node_name_;
  std::size_t gid_size_ = 24;
  eprosima::fastdds::dds::Publisher* graph_publisher_ = nullptr;  // its own: endpoints() leaves it out
  eprosima::fastdds::dds::DataWriter* graph_writer_ = nullptr;
};

}  // namespace follow::dds

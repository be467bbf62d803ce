#include "follow_dds/names.hpp"

#include <cctype>

namespace follow::dds {
namespace {

[[noreturn]] void reject(std::string_view what, std::string_view name, std::string_view rule) {
  throw InvalidName("invalid ROS " + std::string(what) + " name '" + std::string(name) + "': " +
                    std::string(rule));
}

bool is_token_char(char c) { return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_'; }

}  // namespace

void validate_ros_name(std::string_view name, std::string_view what) {
  if (name.empty()) reject(what, name, "must not be empty");
  if (name.size() > 1 && name.back() == '/') reject(what, name, "must not end with '/'");
  if (name.find("__") != std::string_view::npos) reject(what, name, "must not contain '__'");
  if (name == "/") {
    if (what == "namespace") return;
    reject(what, name, "must name something below '/'");
  }
  std::size_t start = name.front() == '/' ? 1 : 0;
  while (start <= name.size()) {
    std::size_t end = name.find('/', start);
    if (end == std::string_view::npos) end = name.size();
    const std::string_view token = name.substr(start, end - start);
    if (token.empty()) reject(what, name, "must not contain an empty token ('//')");
    if (std::isdigit(static_cast<unsigned char>(token.front())) != 0)
      reject(what, name, "token '" + std::string(token) + "' must not start with a digit");
    for (char c : token) {
      if (!is_token_char(c))
        reject(what, name, "character '" + std::string(1, c) + "' is not alphanumeric or '_'");
    }
    start = end + 1;
  }
}

std::string qualify_ros_name(std::string_view ns, std::string_view name) {
  validate_ros_name(name, "topic");
  if (name.front() == '/') return std::string(name);
  std::string fq = ns.empty() ? std::string("/") : std::string(ns);
  validate_ros_name(fq, "namespace");
  if (fq.front() != '/') fq.insert(fq.begin(), '/');
  if (fq.back() != '/') fq.push_back('/');
  return fq + std::string(name);
}

std::string ros_to_dds_topic(std::string_view ns, std::string_view name) {
  return "rt" + qualify_ros_name(ns, name);
}

std::optional<std::string> dds_to_ros_topic(std::string_view dds_topic) {
  if (dds_topic.size() < 4 || dds_topic.substr(0, 3) != "rt/") return std::nullopt;
  return std::string(dds_topic.substr(2));
}

std::string ros_to_dds_type(std::string_view ros_type) {
  const std::size_t first = ros_type.find('/');
  const std::size_t last = ros_type.rfind('/');
  if (first == std::string_view::npos || first == last || first == 0 || last + 1 >= ros_type.size())
    throw InvalidName("invalid ROS type name '" + std::string(ros_type) +
                      "': expected <package>/<msg|srv>/<Name>");
  const std::string_view pkg = ros_type.substr(0, first);
  const std::string_view kind = ros_type.substr(first + 1, last - first - 1);
  const std::string_view name = ros_type.substr(last + 1);
  return std::string(pkg) + "::" + std::string(kind) + "::dds_::" + std::string(name) + "_";
}

std::optional<std::string> dds_to_ros_type(std::string_view dds_type) {
  const std::size_t mark = dds_type.find("::dds_::");
  if (mark == std::string_view::npos || dds_type.size() < mark + 9 || dds_type.back() != '_')
    return std::nullopt;
  std::string prefix(dds_type.substr(0, mark));
  const std::size_t sep = prefix.find("::");
  if (sep == std::string::npos) return std::nullopt;
  prefix.replace(sep, 2, "/");
  const std::string_view name = dds_type.substr(mark + 8, dds_type.size() - mark - 9);
  return prefix + "/" + std::string(name);
}

}  // namespace follow::dds

#include "follow_dds/participant.hpp"

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <thread>

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/qos/PublisherQos.hpp>
#include <fastdds/dds/subscriber/qos/SubscriberQos.hpp>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>

#include "follow_dds/domain.hpp"
#include "follow_dds/graph_info.hpp"
#include "follow_dds/names.hpp"
#include "follow_dds/raw.hpp"
#include "follow_dds/security.hpp"

namespace follow::dds {
namespace fdds = eprosima::fastdds::dds;
namespace rtps = eprosima::fastrtps::rtps;

TransportProfile parse_transport_profile(std::string_view text) {
  if (text == "default" || text == "shm") return TransportProfile::kDefault;
  if (text == "udp") return TransportProfile::kUdpOnly;
  if (text == "xml") return TransportProfile::kXml;
  throw ConfigError("transport '" + std::string(text) + "' is not one of: default, udp, xml");
}

namespace detail {
void wait_until_matched(const std::function<int()>& count, int want, Duration timeout,
                        const std::string& topic, const std::string& type, const char* peer) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (count() < want) {
    if (std::chrono::steady_clock::now() >= deadline) {
      throw TimeoutError("no " + std::string(peer) + " matched on '" + topic + "' [" + type +
                         "] within " + std::to_string(timeout.count()) + " s (" +
                         std::to_string(count()) + " of " + std::to_string(want) +
                         "); is the peer running, in the same domain, with compatible QoS?");
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
}
}  // namespace detail

namespace {

rtps::Locator_t udp_locator(const char* address, std::uint32_t port) {
  rtps::Locator_t locator;
  locator.kind = LOCATOR_KIND_UDPv4;
  eprosima::fastrtps::rtps::IPLocator::setIPv4(locator, address);
  locator.port = port;
  return locator;
}

fdds::DomainParticipantQos participant_qos(const ParticipantOptions& options, int domain_id,
                                           const std::optional<SecurityFiles>& security) {
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  fdds::DomainParticipantQos qos = factory->get_default_participant_qos();
  qos.name(options.name);
  if (security)
    for (const auto& [name, value] : security->properties()) qos.properties().properties().emplace_back(name, value);
  // As rmw does: the security enclave in the user data ("/" without SROS2).
  const std::string enclave = "enclave=/;";
  qos.user_data().data_vec(std::vector<eprosima::fastrtps::rtps::octet>(enclave.begin(), enclave.end()));
  // A killed peer is forgotten after its lease: 5 s, not Fast DDS's 20, so a supervisor
  // that restarts a node waits no longer than that for the survivors to drop the dead one.
  auto& discovery = qos.wire_protocol().builtin.discovery_config;
  discovery.leaseDuration = eprosima::fastrtps::Duration_t(options.lease_seconds);
  discovery.leaseDuration_announcementperiod = eprosima::fastrtps::Duration_t(options.lease_seconds / 5.0);
  if (options.transport == TransportProfile::kXml) {
    if (std::getenv("FASTRTPS_DEFAULT_PROFILES_FILE") == nullptr)
      throw ConfigError("transport 'xml' needs FASTRTPS_DEFAULT_PROFILES_FILE to name a profile file");
    return qos;
  }
  const bool local = options.localhost_only.value_or(localhost_only_from_env());
  auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
  udp->maxInitialPeersRange = options.max_local_participants;
  if (local) udp->interfaceWhiteList.emplace_back("127.0.0.1");
  qos.transport().use_builtin_transports = false;
  // Secured participants talk UDP alone: with shared memory beside it, Fast DDS 2.9 left
  // some pairs of secured participants unauthenticated for good when many started at once
  // (4 of 14 processes never matched; over UDP alone, 16 of 16 did).
  if (options.transport == TransportProfile::kDefault && !security) {
    auto shm = std::make_shared<eprosima::fastdds::rtps::SharedMemTransportDescriptor>();
    shm->segment_size(options.shm_segment_bytes);
    shm->max_message_size(options.shm_segment_bytes / 2);
    shm->port_queue_capacity(options.shm_port_queue);
    qos.transport().user_transports.push_back(shm);
  }
  qos.transport().user_transports.push_back(udp);
  // Unicast discovery of the other participants on this host (port 0: every participant
  // id up to maxInitialPeersRange); multicast as well unless confined to loopback.
  auto& peers = qos.wire_protocol().builtin.initialPeersList;
  peers.push_back(udp_locator("127.0.0.1", 0));
  if (!local) {
    const std::uint32_t port = 7400u + 250u * static_cast<std::uint32_t>(domain_id);
    peers.push_back(udp_locator("239.255.0.1", port));
  }
  return qos;
}

}  // namespace

std::pair<std::string, std::string> parse_remap(std::string_view text, std::string_view ns) {
  const auto sep = text.find(":=");
  if (sep == std::string_view::npos || sep == 0 || sep + 2 == text.size())
    throw ConfigError("remapping '" + std::string(text) + "' is not FROM:=TO");
  return {qualify_ros_name(ns, text.substr(0, sep)), qualify_ros_name(ns, text.substr(sep + 2))};
}

Participant::Participant(const ParticipantOptions& options)
    : domain_id_(resolve_domain_id(options.domain_id)), namespace_(options.ros_namespace), remaps_(options.remaps) {
  validate_ros_name(namespace_, "namespace");
  if (namespace_.front() != '/') namespace_.insert(namespace_.begin(), '/');
  for (const auto& [from, to] : remaps_) {
    validate_ros_name(from, "remapped topic");
    validate_ros_name(to, "remapping target");
  }
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  const auto security =
      options.security_from_environment ? security_from_environment(options.name) : std::optional<SecurityFiles>();
  participant_ = factory->create_participant(domain_id_, participant_qos(options, domain_id_, security));
  if (participant_ == nullptr)
    throw DdsError("could not create DDS participant '" + options.name + "' in domain " +
                   std::to_string(domain_id_) + (security ? " with DDS-Security (see Fast DDS's log above)" : ""));
  publisher_ = participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  subscriber_ = participant_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  if (publisher_ == nullptr || subscriber_ == nullptr) {
    participant_->delete_contained_entities();
    factory->delete_participant(participant_);
    throw DdsError("could not create publisher/subscriber of participant '" + options.name + "'");
  }
  if (options.ros_graph) {
    try {
      node_name_ = options.name;
      if (node_name_.empty() || std::isdigit(static_cast<unsigned char>(node_name_.front())) ||
          node_name_.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_") !=
              std::string::npos)
        throw InvalidName("node name '" + node_name_ + "': letters, digits and '_', not starting with a digit");
      const char* distro = std::getenv("ROS_DISTRO");
      gid_size_ = gid_size_for_distro(distro ? distro : "");
      graph_publisher_ = participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
      auto* topic = topic_for(std::string("/") + kRosDiscoveryTopic,
                              fdds::TypeSupport(new RawType(kParticipantEntitiesInfoType, 64 * 1024)));
      fdds::DataWriterQos qos = writer_qos(QosPreset::kLatched, 1);
      graph_writer_ = graph_publisher_ ? graph_publisher_->create_datawriter(topic, qos) : nullptr;
      if (graph_writer_ == nullptr) throw DdsError("could not create the ros_discovery_info writer");
      announce();
    } catch (...) {
      participant_->delete_contained_entities();
      factory->delete_participant(participant_);
      participant_ = nullptr;
      throw;
    }
  }
}

void Participant::announce() {
  if (graph_writer_ == nullptr) return;
  auto guid_of = [](const eprosima::fastrtps::rtps::GUID_t& g) {
    Guid out{};
    std::copy(g.guidPrefix.value, g.guidPrefix.value + 12, out.begin());
    std::copy(g.entityId.value, g.entityId.value + 4, out.begin() + 12);
    return out;
  };
  NodeEntities node{namespace_, node_name_, {}, {}};
  std::vector<fdds::DataWriter*> writers;
  publisher_->get_datawriters(writers);
  for (const fdds::DataWriter* w : writers) node.writers.push_back(guid_of(w->guid()));
  std::vector<fdds::DataReader*> readers;
  subscriber_->get_datareaders(readers);
  for (const fdds::DataReader* r : readers) node.readers.push_back(guid_of(r->guid()));
  RawSample sample{participant_entities_info_cdr(guid_of(participant_->guid()), {node}, gid_size_)};
  graph_writer_->write(&sample);
}

Participant::~Participant() {
  if (participant_ == nullptr) return;
  participant_->delete_contained_entities();
  fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
}

fdds::Topic* Participant::topic_for(std::string_view ros_name, fdds::TypeSupport type) {
  std::string qualified = qualify_ros_name(namespace_, ros_name);
  if (auto it = remaps_.find(qualified); it != remaps_.end()) qualified = it->second;
  const std::string dds_name = ros_to_dds_topic("/", qualified);
  // Match by type name alone, as ROS 2 does: no type object, no type information.
  type->auto_fill_type_object(false);
  type->auto_fill_type_information(false);
  const std::string type_name = type.get_type_name();
  if (auto it = topics_.find(dds_name); it != topics_.end()) {
    if (it->second->get_type_name() != type_name)
      throw DdsError("topic '" + dds_name + "' is already used with type " +
                     it->second->get_type_name() + ", not " + type_name);
    return it->second;
  }
  if (participant_->find_type(type_name).empty() &&
      type.register_type(participant_) != eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK)
    throw DdsError("could not register type " + type_name);
  fdds::Topic* topic = participant_->create_topic(dds_name, type_name, fdds::TOPIC_QOS_DEFAULT);
  if (topic == nullptr) throw DdsError("could not create topic '" + dds_name + "' [" + type_name + "]");
  topics_.emplace(dds_name, topic);
  return topic;
}

std::vector<EndpointMatch> Participant::endpoints() const {
  std::vector<EndpointMatch> out;
  auto describe = [](const fdds::TopicDescription* t) {
    return std::make_pair(dds_to_ros_topic(t->get_name()).value_or(t->get_name()), t->get_type_name());
  };
  std::vector<fdds::DataWriter*> writers;
  publisher_->get_datawriters(writers);
  for (const fdds::DataWriter* w : writers) {
    fdds::PublicationMatchedStatus st;
    const_cast<fdds::DataWriter*>(w)->get_publication_matched_status(st);
    auto [topic, type] = describe(w->get_topic());
    out.push_back({topic, type, true, st.current_count});
  }
  std::vector<fdds::DataReader*> readers;
  subscriber_->get_datareaders(readers);
  for (const fdds::DataReader* r : readers) {
    fdds::SubscriptionMatchedStatus st;
    const_cast<fdds::DataReader*>(r)->get_subscription_matched_status(st);
    auto [topic, type] = describe(r->get_topicdescription());
    out.push_back({topic, type, false, st.current_count});
  }
  return out;
}

std::string Participant::creation_failure(const char* what, const fdds::Topic* topic,
                                          const char* qos_label) {
  return std::string("could not create ") + what + " on '" + topic->get_name() + "' [" +
         topic->get_type_name() + "] with QoS " + qos_label;
}

}  // namespace follow::dds

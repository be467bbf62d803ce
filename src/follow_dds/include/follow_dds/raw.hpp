#pragma once
// A reader (or writer) of a topic's serialized samples as they travel: the CDR bytes with
// their 4-byte encapsulation header, never deserialized. It registers under the type name
// of the generated type `PubSubType` (and takes its size bound), so it matches the writers
// of that type as a typed reader would. What a recorder needs: the bytes a writer sent.
#include <cstdint>
#include <cstring>
#include <functional>
#include <vector>

#include <fastdds/dds/topic/TopicDataType.hpp>

namespace follow::dds {

struct RawSample {
  std::vector<std::uint8_t> bytes;  ///< encapsulation header, then the CDR body
};

/// Serialized samples of the type named `name`, at most `max_size` bytes each.
class RawType : public eprosima::fastdds::dds::TopicDataType {
 public:
  using type = RawSample;

  RawType(const char* name, std::uint32_t max_size) {
    setName(name);
    m_typeSize = max_size;
    m_isGetKeyDefined = false;
  }

  bool serialize(void* data, eprosima::fastrtps::rtps::SerializedPayload_t* payload) override {
    const auto& s = static_cast<RawSample*>(data)->bytes;
    if (s.size() < 4 || s.size() > payload->max_size) return false;
    std::memcpy(payload->data, s.data(), s.size());
    payload->length = static_cast<std::uint32_t>(s.size());
    payload->encapsulation = s[1] == 1 ? CDR_LE : CDR_BE;
    return true;
  }
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override {
    auto& s = static_cast<RawSample*>(data)->bytes;
    s.assign(payload->data, payload->data + payload->length);
    return true;
  }
  std::function<std::uint32_t()> getSerializedSizeProvider(void* data) override {
    return [data] { return static_cast<std::uint32_t>(static_cast<RawSample*>(data)->bytes.size()); };
  }
  void* createData() override { return new RawSample(); }
  void deleteData(void* data) override { delete static_cast<RawSample*>(data); }
  bool getKey(void*, eprosima::fastrtps::rtps::InstanceHandle_t*, bool) override { return false; }
};

/// Serialized samples of the generated type `PubSubType`: its name and its size bound.
template <class PubSubType>
class RawPubSubType : public RawType {
 public:
  RawPubSubType() : RawType(PubSubType().getName(), PubSubType().m_typeSize) {}
};

}  // namespace follow::dds

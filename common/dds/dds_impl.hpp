// Template definitions for dds.hpp. Include dds.hpp, not this file.
#pragma once

namespace qs::dds {

// Maps an idlc-generated C struct to its topic descriptor; specialised by QS_DDS_TYPE.
template <class T>
struct TypeTraits;

template <class T>
Topic<T>::Topic(const Participant& participant, const std::string& name)
    : Entity(check(dds_create_topic(participant.handle(), TypeTraits<T>::descriptor(), name.c_str(),
                                    nullptr, nullptr),
                   "dds_create_topic")),
      name_(name) {}

template <class T>
Writer<T>::Writer(const Publisher& publisher, const Topic<T>& topic, const Qos& qos)
    : Entity(check(dds_create_writer(publisher.handle(), topic.handle(), qos.get(), nullptr),
                   "dds_create_writer")) {}

template <class T>
void Writer<T>::write(const T& sample) const {
  check(dds_write(handle(), &sample), "dds_write");
}

template <class T>
void Writer<T>::write(const T& sample, dds_time_t source_timestamp) const {
  check(dds_write_ts(handle(), &sample, source_timestamp), "dds_write_ts");
}

template <class T>
size_t Writer<T>::matched_readers() const {
  dds_publication_matched_status_t st;
  check(dds_get_publication_matched_status(handle(), &st), "dds_get_publication_matched_status");
  return st.current_count;
}

template <class T>
Reader<T>::Reader(const Subscriber& subscriber, const Topic<T>& topic, const Qos& qos)
    : Entity(check(dds_create_reader(subscriber.handle(), topic.handle(), qos.get(), nullptr),
                   "dds_create_reader")) {}

template <class T>
size_t Reader<T>::matched_writers() const {
  dds_subscription_matched_status_t st;
  check(dds_get_subscription_matched_status(handle(), &st), "dds_get_subscription_matched_status");
  return st.current_count;
}

template <class T>
template <class F>
size_t Reader<T>::take_each(F&& fn, uint32_t max) const {
  constexpr uint32_t kBatch = 64;
  void* samples[kBatch];
  dds_sample_info_t infos[kBatch];
  size_t valid = 0;
  while (max > 0) {
    const uint32_t want = max < kBatch ? max : kBatch;
    samples[0] = nullptr;  // ask for a loan
    const dds_return_t n = check(dds_take(handle(), samples, infos, want, want), "dds_take");
    for (dds_return_t i = 0; i < n; ++i) {
      if (infos[i].valid_data) {
        fn(*static_cast<const T*>(samples[i]), infos[i]);
        ++valid;
      }
    }
    if (n > 0) check(dds_return_loan(handle(), samples, n), "dds_return_loan");
    if (static_cast<uint32_t>(n) < want) break;
    max -= static_cast<uint32_t>(n);
  }
  return valid;
}

}  // namespace qs::dds

#include "common/dds/raw.hpp"

#include <dds/ddsi/ddsi_serdata.h>
#include <dds/ddsi/ddsi_sertype.h>

#include <algorithm>
#include <cstring>
#include <memory>

namespace qs::dds {

// ---- topic

RawTopic::RawTopic(const Participant& participant, const std::string& name,
                   const dds_topic_descriptor_t* descriptor)
    : Entity(
          check(dds_create_topic(participant.handle(), descriptor, name.c_str(), nullptr, nullptr),
                "dds_create_topic")),
      name_(name),
      type_name_(descriptor->m_typename) {}

// ---- writer directory

WriterDirectory::WriterDirectory(const Participant& participant) : discovery_(participant) {}

std::string WriterDirectory::participant_name(const dds_guid_t& key) {
  // participants are discovered before their endpoints: one refresh finds a new one
  std::string name = discovery_.participant_name(key);
  if (name.empty()) {
    discovery_.refresh();
    name = discovery_.participant_name(key);
  }
  return name;
}

const WriterInfo& WriterDirectory::lookup(dds_entity_t reader, dds_instance_handle_t publication) {
  std::lock_guard lock(mutex_);
  auto it = writers_.find(publication);
  if (it != writers_.end()) return it->second;
  WriterInfo info;
  if (dds_builtintopic_endpoint_t* ep = dds_get_matched_publication_data(reader, publication)) {
    info.known = true;
    uint32_t n = 0;
    char** names = nullptr;
    if (ep->qos && dds_qget_partition(ep->qos, &n, &names)) {
      for (uint32_t i = 0; i < n; ++i) {
        info.partitions.emplace_back(names[i]);
        dds_free(names[i]);
      }
      dds_free(names);
    }
    dds_reliability_kind_t kind;
    dds_duration_t blocking;
    info.reliable = ep->qos && dds_qget_reliability(ep->qos, &kind, &blocking) &&
                    kind == DDS_RELIABILITY_RELIABLE;
    info.participant = participant_name(ep->participant_key);
    dds_builtintopic_free_endpoint(ep);
  }
  return writers_.emplace(publication, std::move(info)).first->second;
}

void WriterDirectory::note_matched(dds_entity_t reader) {
  const dds_return_t n =
      check(dds_get_matched_publications(reader, nullptr, 0), "dds_get_matched_publications");
  std::vector<dds_instance_handle_t> handles(static_cast<size_t>(n));
  const dds_return_t got =
      check(dds_get_matched_publications(reader, handles.data(), handles.size()),
            "dds_get_matched_publications");
  handles.resize(std::min(handles.size(), static_cast<size_t>(got)));
  for (dds_instance_handle_t h : handles) lookup(reader, h);
}

// ---- reader

RawReader::RawReader(const Subscriber& subscriber, const Entity& topic, const Qos& qos,
                     WriterDirectory& directory)
    : Entity(check(dds_create_reader(subscriber.handle(), topic.handle(), qos.get(), nullptr),
                   "dds_create_reader")),
      directory_(&directory),
      data_(handle()) {
  check(dds_set_status_mask(handle(), DDS_SUBSCRIPTION_MATCHED_STATUS), "dds_set_status_mask");
}

void RawReader::attach(WaitSet& waitset, intptr_t tag) const {
  waitset.attach(*this, tag);
  waitset.attach(data_, tag);
}

size_t RawReader::take(const std::function<void(RawSample&&)>& fn, uint32_t max) {
  // newly matched writers first: they may be gone by the time their samples are taken.
  // Reading the status also resets its trigger, so the waitset does not fire again.
  dds_subscription_matched_status_t st;
  check(dds_get_subscription_matched_status(handle(), &st), "dds_get_subscription_matched_status");
  if (st.total_count != noted_matches_) {
    directory_->note_matched(handle());
    noted_matches_ = st.total_count;
  }

  constexpr uint32_t kBatch = 64;
  ddsi_serdata* data[kBatch];
  dds_sample_info_t infos[kBatch];
  size_t valid = 0;
  while (max > 0) {
    const uint32_t want = std::min(max, kBatch);
    const dds_return_t n =
        check(dds_takecdr(handle(), data, want, infos, DDS_ANY_STATE), "dds_takecdr");
    const dds_time_t now = dds_time();
    // copy the whole batch out and release it before fn runs, so that fn may throw
    std::vector<RawSample> batch;
    batch.reserve(static_cast<size_t>(n));
    for (dds_return_t i = 0; i < n; ++i) {
      if (infos[i].valid_data) {
        RawSample& s = batch.emplace_back();
        s.cdr.resize(ddsi_serdata_size(data[i]));
        ddsi_serdata_to_ser(data[i], 0, s.cdr.size(), s.cdr.data());
        s.source_time = infos[i].source_timestamp;
        s.reception_time = now;
        s.publication = infos[i].publication_handle;
        s.instance = infos[i].instance_handle;
      }
      ddsi_serdata_unref(data[i]);
    }
    for (RawSample& s : batch) {
      s.writer = &directory_->lookup(handle(), s.publication);
      fn(std::move(s));
      ++valid;
    }
    if (static_cast<uint32_t>(n) < want) break;
    max -= static_cast<uint32_t>(n);
  }
  return valid;
}

size_t RawReader::matched_writers() const {
  dds_subscription_matched_status_t st;
  check(dds_get_subscription_matched_status(handle(), &st), "dds_get_subscription_matched_status");
  return st.current_count;
}

RawReader::LossStatus RawReader::loss_status() const {
  dds_sample_lost_status_t lost;
  dds_sample_rejected_status_t rejected;
  check(dds_get_sample_lost_status(handle(), &lost), "dds_get_sample_lost_status");
  check(dds_get_sample_rejected_status(handle(), &rejected), "dds_get_sample_rejected_status");
  return {lost.total_count, rejected.total_count};
}

// ---- writer

namespace {

// A serdata that only holds recorded bytes. The writer converts it to its own type with
// ddsi_serdata_ref_as_type, which asks for the bytes (to_ser_ref) and parses them with
// the writer type's from_ser_iov; that parse is what rejects a corrupt blob. Nothing else
// is ever asked of it, so the remaining operations are inert.
struct BlobSerdata {
  ddsi_serdata c;
  uint32_t size;
  std::unique_ptr<uint8_t[]> bytes;  // size rounded up to 4, zero padded
};

const BlobSerdata* blob(const ddsi_serdata* d) { return reinterpret_cast<const BlobSerdata*>(d); }

uint32_t blob_get_size(const ddsi_serdata* d) { return blob(d)->size; }

void blob_free(ddsi_serdata* d) { delete reinterpret_cast<BlobSerdata*>(d); }

void blob_to_ser(const ddsi_serdata* d, size_t off, size_t sz, void* buf) {
  std::memcpy(buf, blob(d)->bytes.get() + off, sz);
}

ddsi_serdata* blob_to_ser_ref(const ddsi_serdata* d, size_t off, size_t sz, ddsrt_iovec_t* ref) {
  ref->iov_base = blob(d)->bytes.get() + off;
  ref->iov_len = sz;
  return ddsi_serdata_ref(d);
}

void blob_to_ser_unref(ddsi_serdata* d, const ddsrt_iovec_t*) { ddsi_serdata_unref(d); }

bool blob_eqkey(const ddsi_serdata* a, const ddsi_serdata* b) { return a == b; }
ddsi_serdata* blob_from_ser(const ddsi_sertype*, ddsi_serdata_kind, const nn_rdata*, size_t) {
  return nullptr;
}
ddsi_serdata* blob_from_ser_iov(const ddsi_sertype*, ddsi_serdata_kind, ddsrt_msg_iovlen_t,
                                const ddsrt_iovec_t*, size_t) {
  return nullptr;
}
ddsi_serdata* blob_from_keyhash(const ddsi_sertype*, const ddsi_keyhash*) { return nullptr; }
ddsi_serdata* blob_from_sample(const ddsi_sertype*, ddsi_serdata_kind, const void*) {
  return nullptr;
}
bool blob_to_sample(const ddsi_serdata*, void*, void**, void*) { return false; }
ddsi_serdata* blob_to_untyped(const ddsi_serdata*) { return nullptr; }
bool blob_untyped_to_sample(const ddsi_sertype*, const ddsi_serdata*, void*, void**, void*) {
  return false;
}
size_t blob_print(const ddsi_sertype*, const ddsi_serdata*, char* buf, size_t) {
  buf[0] = 0;
  return 0;
}
void blob_get_keyhash(const ddsi_serdata*, ddsi_keyhash* buf, bool) {
  std::memset(buf, 0, sizeof *buf);
}
#ifdef DDS_HAS_SHM
uint32_t blob_iox_size(const ddsi_serdata*) { return 0; }
ddsi_serdata* blob_from_iox(const ddsi_sertype*, ddsi_serdata_kind, void*, void*) {
  return nullptr;
}
#endif

void type_free(ddsi_sertype*) {}
void type_zero_samples(const ddsi_sertype*, void*, size_t) {}
void type_realloc_samples(void** ptrs, const ddsi_sertype*, void*, size_t, size_t count) {
  for (size_t i = 0; i < count; ++i) ptrs[i] = nullptr;
}
void type_free_samples(const ddsi_sertype*, void**, size_t, dds_free_op_t) {}
bool type_equal(const ddsi_sertype* a, const ddsi_sertype* b) { return a == b; }
uint32_t type_hash(const ddsi_sertype*) { return 0; }
size_t type_serialized_size(const ddsi_sertype*, const void*) { return SIZE_MAX; }
bool type_serialize_into(const ddsi_sertype*, const void*, void*, size_t) { return false; }

// The one sertype every blob belongs to. It is never registered with a domain; writers
// only compare it with their own type and call its serdata operations.
const ddsi_sertype* blob_type() {
  static const ddsi_sertype* const type = [] {
    static ddsi_serdata_ops serdata_ops{};
    serdata_ops.eqkey = blob_eqkey;
    serdata_ops.get_size = blob_get_size;
    serdata_ops.from_ser = blob_from_ser;
    serdata_ops.from_ser_iov = blob_from_ser_iov;
    serdata_ops.from_keyhash = blob_from_keyhash;
    serdata_ops.from_sample = blob_from_sample;
    serdata_ops.to_ser = blob_to_ser;
    serdata_ops.to_ser_ref = blob_to_ser_ref;
    serdata_ops.to_ser_unref = blob_to_ser_unref;
    serdata_ops.to_sample = blob_to_sample;
    serdata_ops.to_untyped = blob_to_untyped;
    serdata_ops.untyped_to_sample = blob_untyped_to_sample;
    serdata_ops.free = blob_free;
    serdata_ops.print = blob_print;
    serdata_ops.get_keyhash = blob_get_keyhash;
#ifdef DDS_HAS_SHM
    serdata_ops.get_sample_size = blob_iox_size;
    serdata_ops.from_iox_buffer = blob_from_iox;
#endif
    static ddsi_sertype_ops type_ops{};
    type_ops.version = ddsi_sertype_v0;  // what lets a writer convert the blob to its type
    type_ops.free = type_free;
    type_ops.zero_samples = type_zero_samples;
    type_ops.realloc_samples = type_realloc_samples;
    type_ops.free_samples = type_free_samples;
    type_ops.equal = type_equal;
    type_ops.hash = type_hash;
    type_ops.get_serialized_size = type_serialized_size;
    type_ops.serialize_into = type_serialize_into;
    static ddsi_sertype t{};
    ddsi_sertype_init(&t, "qs::dds::RawBlob", &type_ops, &serdata_ops, false);
    return &t;
  }();
  return type;
}

// A new blob serdata holding a copy of the bytes, with one reference.
ddsi_serdata* make_blob(const uint8_t* cdr, size_t size, dds_time_t source_time) {
  auto* b = new BlobSerdata;
  ddsi_serdata_init(&b->c, blob_type(), SDK_DATA);
  b->size = static_cast<uint32_t>(size);
  const size_t padded = (size + 3) & ~size_t{3};
  b->bytes.reset(new uint8_t[padded]());
  std::memcpy(b->bytes.get(), cdr, size);
  b->c.statusinfo = 0;
  b->c.timestamp.v = source_time;
  return &b->c;
}

}  // namespace

RawWriter::RawWriter(const Publisher& publisher, const Entity& topic, const Qos& qos)
    : Entity(check(dds_create_writer(publisher.handle(), topic.handle(), qos.get(), nullptr),
                   "dds_create_writer")) {}

void RawWriter::write(const uint8_t* cdr, size_t size, dds_time_t source_time) const {
  // the encapsulation header alone is 4 bytes; the protocol caps a sample below 4 GB
  if (size < 4 || size > UINT32_MAX)
    throw Error("raw sample of " + std::to_string(size) + " bytes", DDS_RETCODE_BAD_PARAMETER);
  if (source_time < 0) throw Error("raw sample timestamp", DDS_RETCODE_BAD_PARAMETER);
  // dds_forwardcdr keeps the blob's timestamp and consumes its one reference on every path
  check(dds_forwardcdr(handle(), make_blob(cdr, size, source_time)),
        "dds_forwardcdr (is the sample a valid instance of the topic's type?)");
}

void RawWriter::write(const std::vector<uint8_t>& cdr) const { write(cdr, dds_time()); }

size_t RawWriter::matched_readers() const {
  dds_publication_matched_status_t st;
  check(dds_get_publication_matched_status(handle(), &st), "dds_get_publication_matched_status");
  return st.current_count;
}

bool RawWriter::wait_for_acks(std::chrono::milliseconds timeout) const {
  return writer_wait_for_acks(handle(), timeout);
}

}  // namespace qs::dds

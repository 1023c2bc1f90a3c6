#pragma once
// The Cyclone DDS backend of the bus contract (Cyclone's C API; Debian ships
// no Cyclone C++ binding). No Cyclone header is included here, so that only
// this backend's sources see the vendor: entity handles are Cyclone's
// dds_entity_t, which is an int32_t (checked where it is used).

#include <array>
#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <thread>

#include "smcpc/transport/dds_bus.hpp"

namespace smcpc::transport {

namespace cyclonedds {
class Participant;
class RateLimiter;
}  // namespace cyclonedds

/// A bus over Cyclone DDS. Throws std::invalid_argument for a domain id
/// outside 0..232 and std::runtime_error with Cyclone's own error text when
/// an entity cannot be created.
std::unique_ptr<DdsBus> make_cyclonedds_bus(const DdsOptions& options);

/// One participant with a writer per topic (created at construction) and a
/// reader per subscribed topic. Handlers run on one delivery thread per bus
/// (started with the first subscription), never on the publisher's thread:
/// Cyclone delivers to readers of the same process synchronously inside
/// dds_write, and a listener would run the handler there.
class CycloneDdsBus final : public DdsBus {
 public:
  explicit CycloneDdsBus(const DdsOptions& options);
  ~CycloneDdsBus() override;

  /// Readers matched by this bus's writer of `topic`, this bus's own reader
  /// included (it gets this bus's samples, as in the in-process bus).
  int matched_readers(Topic topic) const override;
  /// Writers matched by this bus's reader of `topic`, this bus's own writer
  /// included (0 if nothing subscribed to `topic`).
  int matched_writers(Topic topic) const override;

  /// dds_write calls that failed. They are counted and logged at most once a
  /// second, never thrown: publishing sits on the per-step path.
  std::uint64_t write_failures() const;

 protected:
  void write(const runtime::PoseSample& s) override;
  void write(const runtime::PredictionSample& s) override;
  void write(const runtime::CommandSample& s) override;
  void write(const runtime::ActuationSample& s) override;
  void write(const runtime::TruthSample& s) override;
  void write(const runtime::StatusSample& s) override;
  void open_reader(Topic topic) override;

 private:
  using Entity = std::int32_t;  // dds_entity_t
  // The waitset's attach value of its own trigger; readers get their topic.
  static constexpr std::intptr_t kWakeUp = -1;

  template <typename T>
  void write_sample(const T& sample);
  template <typename T>
  void create_writer(const DdsOptions& options);
  template <typename T>
  void create_reader();
  void start_delivery();
  void run_delivery();
  void drain(Topic topic);
  template <typename T>
  void drain(Entity reader);
  // Cyclone's listener callbacks, defined next to the vendor types they take.
  struct Callbacks;
  void note_write_failure(Topic topic, std::int32_t rc);

  std::unique_ptr<cyclonedds::Participant> participant_;
  std::array<Entity, kAllTopics.size()> topics_{};
  std::array<Entity, kAllTopics.size()> writers_{};
  // Written by open_reader() on a subscriber's thread, read by
  // matched_writers() and the delivery thread.
  std::array<std::atomic<Entity>, kAllTopics.size()> readers_{};
  Entity waitset_ = 0;         // every reader's read condition, and itself to wake up
  std::mutex delivery_mutex_;  // starting the delivery thread
  std::thread delivery_;
  // Set by the destructor; the delivery thread then stops, and a failing
  // take (its reader is being deleted) is expected, not an error.
  std::atomic<bool> closing_{false};
  std::unique_ptr<cyclonedds::RateLimiter> write_failure_log_;
  std::unique_ptr<cyclonedds::RateLimiter> delivery_error_log_;
  std::unique_ptr<cyclonedds::RateLimiter> qos_log_;
};

}  // namespace smcpc::transport

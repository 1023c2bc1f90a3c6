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
#include <optional>
#include <thread>
#include <vector>

#include "smcpc/transport/dds_bus.hpp"

namespace smcpc::transport {

class RateLimiter;
namespace cyclonedds {
class Participant;
}  // namespace cyclonedds

/// A bus over Cyclone DDS. Throws std::invalid_argument for a domain id
/// outside 0..232 and std::runtime_error with Cyclone's own error text when
/// an entity cannot be created.
std::unique_ptr<DdsBus> make_cyclonedds_bus(const DdsOptions& options);

/// One participant with a writer per written topic (created at
/// construction) and a reader per subscribed topic.
///
/// Delivery::listener (default): a sample from another process is handed to
/// the handlers on Cyclone's receive thread, from a data-available listener.
/// Cyclone delivers to readers of the same process synchronously inside
/// dds_write, so a sample written by this process (any bus of it) is handed
/// to the bus's delivery thread instead: a handler never runs on a
/// publisher's thread, and a handler that publishes cannot recurse.
/// Delivery::waitset: every sample goes through the delivery thread.
class CycloneDdsBus final : public ImplementWrites<CycloneDdsBus> {
 public:
  explicit CycloneDdsBus(const DdsOptions& options);
  ~CycloneDdsBus() override;

  /// Readers matched by this bus's writer of `topic`, this bus's own reader
  /// included (it gets this bus's samples, as in the in-process bus).
  int matched_readers(Topic topic) const override;
  /// Writers matched by this bus's reader of `topic`, this bus's own writer
  /// included (0 if nothing subscribed to `topic`).
  int matched_writers(Topic topic) const override;
  /// Under DDS Security: the handshakes that failed in this process on this
  /// bus's domain (Cyclone DDS logs them; no API tells), each retry counted.
  std::optional<std::uint64_t> rejected_participants() const override;
  bool flush(std::chrono::milliseconds timeout) override;

  /// dds_write calls that failed. They are counted and logged at most once a
  /// second, never thrown: publishing sits on the per-step path.
  std::uint64_t write_failures() const;

 protected:
  template <typename, typename>
  friend class transport::ImplementWrites;
  template <typename T>
  void write_sample(const T& sample, std::size_t writer);
  void open_reader(Topic topic) override;

 private:
  using Entity = std::int32_t;  // dds_entity_t
  // The waitset's attach values of its own trigger and of the guard that
  // listener mode raises for samples it leaves to the delivery thread;
  // readers' conditions (waitset mode) get their topic.
  static constexpr std::intptr_t kWakeUp = -1;
  static constexpr std::intptr_t kDeferred = -2;

  void ensure_topic(Topic topic);
  template <typename T>
  void create_writer(const DdsOptions& options);
  template <typename T>
  void create_reader();
  void start_delivery();
  void run_delivery();
  void drain(Topic topic);
  template <typename T>
  void drain(Entity reader);
  // Listener mode: drain at once, or leave it to the delivery thread when
  // Cyclone calls from inside a dds_write of this process.
  void on_data_available(Topic topic);
  void drain_deferred();
  // Cyclone's listener callbacks, defined next to the vendor types they take.
  struct Callbacks;
  void note_write_failure(Topic topic, std::int32_t rc);

  std::unique_ptr<cyclonedds::Participant> participant_;
  std::array<Entity, bus::kTopicCount> topics_{};
  // Per topic, a writer per partition of DdsBus::writer_partitions().
  std::array<std::vector<Entity>, bus::kTopicCount> writers_{};
  // Written by open_reader() on a subscriber's thread, read by
  // matched_writers() and the delivery thread.
  std::array<std::atomic<Entity>, bus::kTopicCount> readers_{};
  Entity waitset_ = 0;   // itself to wake up; the deferred guard or every reader's read condition
  Entity deferred_ = 0;  // guard condition raised when deferred_topics_ is non-empty
  std::atomic<unsigned> deferred_topics_{0};  // bit per topic left to the delivery thread
  // One drain at a time per topic (the receive thread and the delivery
  // thread may both drain in listener mode): takes and handlers stay in order.
  std::array<std::mutex, bus::kTopicCount> drain_mutex_;
  std::mutex delivery_mutex_;  // starting the delivery thread
  std::thread delivery_;
  // Set by the destructor; the delivery thread then stops, and a failing
  // take (its reader is being deleted) is expected, not an error.
  std::atomic<bool> closing_{false};
  std::unique_ptr<RateLimiter> write_failure_log_;
  std::unique_ptr<RateLimiter> delivery_error_log_;
  std::unique_ptr<RateLimiter> qos_log_;
};

}  // namespace smcpc::transport

#pragma once
// Marks the thread that is inside one of this process's dds_write calls.
// Cyclone delivers to a reader of the same process synchronously within
// dds_write and runs that reader's listener there; the listener looks at
// this mark to leave such samples to the delivery thread.

namespace smcpc::transport::cyclonedds {

inline thread_local int writes_in_progress = 0;

class WriteScope {
 public:
  WriteScope() { ++writes_in_progress; }
  ~WriteScope() { --writes_in_progress; }
  WriteScope(const WriteScope&) = delete;
  WriteScope& operator=(const WriteScope&) = delete;
};

inline bool inside_write() {
  return writes_in_progress > 0;
}

}  // namespace smcpc::transport::cyclonedds

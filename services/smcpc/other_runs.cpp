#include "other_runs.hpp"

#include <mutex>
#include <thread>

#include "dds_options.hpp"
#include "secure_files.hpp"
#include "security_plan.hpp"
#include "smcpc/transport/factory.hpp"

namespace smcpc::cli {

LiveRuns find_other_runs(const config::Scenario& scenario, const std::string& vendor,
                         const std::string& own_run, std::chrono::milliseconds how_long) {
  auto options = service::dds_options(scenario);
  options.run.clear();
  options.watch_every_run = true;
  options.writes = {};  // it only listens
  service::apply_security(scenario, service::kLauncherSlot, options);
  std::mutex mutex;
  LiveRuns seen;
  {
    const auto watcher = transport::make_dds_bus(vendor, options);
    watcher->subscribe(bus::Handler<bus::StatusSample>([&](const bus::StatusSample& s) {
      if (s.run == own_run) return;  // this run's processes on other hosts
      const std::lock_guard lock(mutex);
      seen[s.run].insert(s.process);
    }));
    std::this_thread::sleep_for(how_long);
  }  // the participant is gone before this run's processes start
  const std::lock_guard lock(mutex);
  return seen;
}

}  // namespace smcpc::cli

// How soon the next query is ready after an answer, in dpb-study's database path: for DPB and
// Greedy at K = 20,000 (a Driver set of 40,000 trajectories paired in halves), one simulated
// participant through the §8.2 schedule (5 batches of 6 queries per condition), each answer
// recorded through dpb::study_tool::study_store::record (the SQLite commit with full sync, and at
// a batch's end tell, the learner state, ask and the next batch) and the next step read. Prints the
// median, 95th percentile and maximum per condition, for answers inside a batch and for the
// answers that end one. Usage: bench_study_latency [participants] [database directory]
#include "study/store.hpp"
#include "study/study_file.hpp"

#include <dpb/study/simulated_participant.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <string>
#include <vector>

#include <unistd.h>

namespace ds = dpb::study;
namespace tool = dpb::study_tool;

int main(int argc, char** argv) {
  const std::size_t participants = argc > 1 ? std::stoul(argv[1]) : 2;
  const std::filesystem::path dir = argc > 2 ? argv[2] : std::filesystem::temp_directory_path();
  tool::study_definition def;
  def.name = "latency";
  def.trajectories.environment = "driver";
  def.trajectories.count = 40000;
  def.trajectories.pairs = "halves";
  def.conditions = {{"DPB", "dpb", nlohmann::json::object()}, {"Greedy", "greedy", nlohmann::json::object()}};
  def.plan.batches = 5;
  def.plan.batch_size = 6;
  const std::filesystem::path db = dir / ("dpb-study-latency-" + std::to_string(::getpid()) + ".db");
  const ds::trajectory_set set = tool::build_trajectories(def, {});
  tool::study_store::create(db, def, set);
  tool::study_store store(db);
  std::cout << "K = " << store.study().pool().size() << " queries, d = " << store.study().dim() << "\n";
  std::map<std::string, std::vector<double>> inside, ending;
  for (std::size_t k = 0; k < participants; ++k) {
    const std::size_t p = store.enroll("bench-" + std::to_string(k));
    const ds::simulated_participant person(store.study(), 100 + k);
    for (ds::step now = store.next(p); now.kind != ds::step_kind::finished; now = store.next(p)) {
      const ds::record r = person.respond(now);
      const auto t0 = std::chrono::steady_clock::now();
      store.record(p, r);
      const ds::step after = store.next(p);
      const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
      if (now.kind != ds::step_kind::query) continue;
      const std::string& name = store.study().conditions()[now.condition].name;
      (now.query + 1 == store.study().plan().batch_size ? ending : inside)[name].push_back(ms);
      (void)after;
    }
  }
  const auto report = [](const char* what, std::map<std::string, std::vector<double>>& m) {
    for (auto& [name, v] : m) {
      std::sort(v.begin(), v.end());
      std::printf("%-7s %-22s n = %3zu  median %7.2f ms  p95 %7.2f ms  max %7.2f ms\n", name.c_str(), what, v.size(),
                  v[v.size() / 2], v[std::min(v.size() - 1, v.size() * 95 / 100)], v.back());
    }
  };
  report("answer inside a batch", inside);
  report("answer ending a batch", ending);
  for (const char* suffix : {"", "-wal", "-shm"}) std::filesystem::remove(db.string() + suffix);
}

// dpb-study: run user studies with dpb (paper §8; docs/study.md).
//
//   dpb-study new STUDY_FILE --db FILE            create a study database from a study file
//   dpb-study simulate --db FILE --participants N run N simulated participants through it
//   dpb-study event --db FILE --participant L --kind K [--text T]
//                                                 record an experimenter event
//   dpb-study status --db FILE                    participants, how far each got, the last events
//   dpb-study export --db FILE --out DIR          everything as CSV
//   dpb-study analyze --db FILE --out DIR         Figures 5 and 6, the tests, REPORT.md, the CSV
//   dpb-study serve --db FILE [--host H] [--port P]
//                                                 the participant's and experimenter's pages

#include "study/analysis.hpp"
#include "study/server.hpp"
#include "study/store.hpp"
#include "study/study_file.hpp"
#include "study/tables.hpp"

#include <dpb/detail/progress.hpp>
#include <dpb/sim/random.hpp>
#include <dpb/study/session.hpp>
#include <dpb/study/simulated_participant.hpp>

#include <CLI/CLI.hpp>

#include <csignal>
#include <cstdio>
#include <ctime>
#include <exception>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <optional>
#include <thread>
#include <string>
#include <vector>

namespace {

namespace ds = dpb::study;
namespace tool = dpb::study_tool;

std::string two_digits(std::size_t k, std::size_t n) {
  const std::size_t width = std::to_string(n > 0 ? n - 1 : 0).size() < 2 ? 2 : std::to_string(n - 1).size();
  std::string s = std::to_string(k);
  return std::string(width > s.size() ? width - s.size() : 0, '0') + s;
}

nlohmann::json vector_json(const Eigen::VectorXd& v) { return std::vector<double>(v.data(), v.data() + v.size()); }

ds::participant_model model_from(const nlohmann::json& a) {
  ds::participant_model m;
  m.change_batch = a.at("change_batch").get<Eigen::Index>();
  m.likert_noise = a.at("likert_noise").get<double>();
  m.rt_floor_ms = a.at("rt_floor_ms").get<double>();
  m.rt_scale_ms = a.at("rt_scale_ms").get<double>();
  m.rt_tau = a.at("rt_tau").get<double>();
  m.rt_noise = a.at("rt_noise").get<double>();
  return m;
}

nlohmann::json model_json(const ds::participant_model& m) {
  return {{"change_batch", m.change_batch}, {"likert_noise", m.likert_noise}, {"rt_floor_ms", m.rt_floor_ms},
          {"rt_scale_ms", m.rt_scale_ms},   {"rt_tau", m.rt_tau},             {"rt_noise", m.rt_noise}};
}

// Runs one simulated participant to the end, resuming where the database left them.
void run_simulated(tool::study_store& store, std::size_t p, dpb::detail::progress_bar& progress) {
  const nlohmann::json& a = store.attributes(p);
  const ds::simulated_participant person(store.study(), a.at("seed").get<std::uint64_t>(), model_from(a));
  for (ds::step now = store.next(p); now.kind != ds::step_kind::finished; now = store.next(p)) {
    if (now.kind == ds::step_kind::paused) {
      store.record(p, ds::experimenter_event{ds::event_kind::resumed, ""});
      continue;
    }
    if (const auto e = person.experimenter_before(now); e && !store.has_event(p, now.condition, now.item, e->kind))
      store.record(p, *e);
    store.record(p, person.respond(now));
    progress.tick();
  }
}

int cmd_new(const std::string& study_file, const std::string& db, const std::string& cache) {
  const tool::study_definition definition = tool::read_study_file(study_file);
  std::cerr << "dpb-study: building the trajectory set of \"" << definition.name << "\"\n";
  std::optional<dpb::detail::progress_bar> bar;
  const auto progress = [&](double fraction) {
    if (!bar) bar.emplace("trajectories", 100);
    const auto target = static_cast<std::size_t>(fraction * 100.0);
    while (bar->done() < target) bar->tick();
  };
  const ds::trajectory_set trajectories = tool::build_trajectories(definition, cache, progress);
  bar.reset();
  tool::study_store::create(db, definition, trajectories);
  const tool::study_store store(db);
  const ds::study& s = store.study();
  std::cout << "created " << db << ": study \"" << s.name() << "\", " << s.trajectories().features.cols()
            << " trajectories (d = " << s.dim() << "), K = " << s.pool().size() << " queries, "
            << s.conditions().size() << " conditions, " << s.plan().batches << " batches of " << s.plan().batch_size
            << ", " << s.items_per_condition() << " items per condition\n";
  return 0;
}

int cmd_simulate(const std::string& db, std::size_t participants, std::optional<std::uint64_t> seed,
                 std::optional<Eigen::Index> change_batch, std::optional<double> likert_noise) {
  tool::study_store store(db);
  const tool::simulation_spec& spec = store.definition().simulation;
  ds::participant_model model = spec.model;
  if (change_batch) model.change_batch = *change_batch;
  if (likert_noise) model.likert_noise = *likert_noise;
  const std::uint64_t base = seed.value_or(spec.seed);
  const std::size_t per = store.study().items_per_condition() * store.study().conditions().size();
  dpb::detail::progress_bar progress("simulated participants", participants * per);
  for (std::size_t k = 0; k < participants; ++k) {
    const std::string label = "sim-" + two_digits(k, participants);
    std::optional<std::size_t> p = store.find(label);
    if (!p) {
      const std::uint64_t person_seed = dpb::sim::derive_seed("dpb-study/simulate/" + label, base);
      const ds::simulated_participant person(store.study(), person_seed, model);  // checks the model
      nlohmann::json a = model_json(model);
      a["seed"] = person_seed;
      a["theta_before"] = vector_json(person.theta_before());
      a["theta_after"] = vector_json(person.theta_after());
      p = store.enroll(label, true, a);
    } else if (!store.session(*p).finished()) {
      std::cerr << "dpb-study: resuming " << label << "\n";
    }
    const auto& st = store.status()[*p];
    progress.tick(st.items_done);
    run_simulated(store, *p, progress);
  }
  progress.finish();
  std::cout << "simulated " << participants << " participants in " << db << "\n";
  return 0;
}

int cmd_event(const std::string& db, const std::string& label, const std::string& kind, const std::string& text) {
  tool::study_store store(db);
  const auto p = store.find(label);
  if (!p) throw dpb::invalid_argument("dpb-study event: --participant \"" + label + "\" is not enrolled");
  store.record(*p, ds::experimenter_event{ds::event_kind_named(kind), text});
  std::cout << "recorded " << kind << " for " << label << "\n";
  return 0;
}

std::string time_text(std::int64_t ms) {
  const std::time_t t = static_cast<std::time_t>(ms / 1000);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buffer[32];
  std::strftime(buffer, sizeof buffer, "%Y-%m-%d %H:%M:%S", &tm);
  return std::string(buffer) + " UTC";
}

int cmd_status(const std::string& db, std::size_t last) {
  const tool::study_store store(db);
  const ds::study& s = store.study();
  std::cout << "study \"" << s.name() << "\": " << store.participants() << " participants, conditions";
  for (const auto& c : s.conditions()) std::cout << ' ' << c.name;
  std::cout << "; " << s.items_per_condition() << " items per condition\n";
  for (const tool::participant_status& p : store.status()) {
    std::cout << "  " << std::left << std::setw(10) << p.label << std::right << (p.simulated ? " (simulated)" : "")
              << "  " << p.items_done << "/" << p.items_total << " items, " << p.answers << " answers";
    if (p.next.kind == ds::step_kind::finished) std::cout << ", finished";
    else
      std::cout << ", next: " << ds::name_of(p.next.kind) << " in " << s.conditions()[p.next.condition].name
                << " (part " << p.next.position + 1 << "), item " << p.next.item;
    std::cout << ", last activity " << time_text(p.last_ms) << "\n";
  }
  const auto events = store.last_events(last);
  if (!events.empty()) std::cout << "last events:\n";
  for (const tool::event_row& e : events)
    std::cout << "  " << time_text(e.recorded_ms) << "  " << store.label(static_cast<std::size_t>(e.participant)) << "  "
              << e.kind << (e.condition.empty() ? "" : " in " + e.condition) << (e.batch >= 0 ? ", batch " + std::to_string(e.batch) : "")
              << (e.text.empty() ? "" : ": " + e.text) << "\n";
  return 0;
}

// Serves until SIGINT or SIGTERM (waited for by a thread of its own, which stops the server).
int cmd_serve(const std::string& db, const tool::server_options& options) {
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);  // every thread started below inherits the mask
  tool::study_store store(db);
  tool::study_server server(store, options);
  const int port = server.bind();
  std::cout << "dpb-study: serving \"" << store.study().name() << "\" at http://" << server.host() << ":" << port
            << "/\nexperimenter page: http://" << server.host() << ":" << port << "/x#token=" << server.token()
            << std::endl;
  std::thread waiter([&] {
    int received = 0;
    sigwait(&signals, &received);
    server.stop();
  });
  server.listen();
  pthread_kill(waiter.native_handle(), SIGTERM);  // wake the waiter if the server stopped on its own
  waiter.join();
  std::cout << "dpb-study: stopped" << std::endl;
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"dpb-study: user studies with people (paper §8): create a study, run it, simulate pilots, analyse it"};
  app.require_subcommand(1);

  std::string study_file, db, cache, out, label, kind, text;
  std::size_t participants = 0, last = 10;
  std::optional<std::uint64_t> seed;
  std::optional<Eigen::Index> change_batch;
  std::optional<double> likert_noise;
  tool::analysis_options analysis;

  CLI::App* create = app.add_subcommand("new", "Create a study database from a study file (JSON; docs/study.md)");
  create->add_option("STUDY_FILE", study_file, "the study file")->required()->check(CLI::ExistingFile);
  create->add_option("--db", db, "the database file to create (must not exist)")->required();
  create->add_option("--cache", cache, "a directory for trajectory-set caches of built-in environments");

  CLI::App* simulate = app.add_subcommand(
      "simulate", "Run simulated participants through the study (docs/study.md, \"Simulated participants\")");
  simulate->add_option("--db", db, "the study database")->required()->check(CLI::ExistingFile);
  simulate->add_option("--participants", participants, "how many (labelled sim-00, sim-01, ...; resumed if present)")
      ->required()->check(CLI::Range(std::size_t(1), std::size_t(100000)));
  simulate->add_option("--seed", seed, "the seed of the simulated people (default: the study file's simulation.seed)");
  simulate->add_option("--change-batch", change_batch, "the batch at which θ* changes, -1 for never (default: the study file's)");
  simulate->add_option("--likert-noise", likert_noise, "σ of the Likert answers' noise (default: the study file's)");

  CLI::App* event = app.add_subcommand("event", "Record an experimenter event for a participant");
  event->add_option("--db", db, "the study database")->required()->check(CLI::ExistingFile);
  event->add_option("--participant", label, "the participant's label")->required();
  event->add_option("--kind", kind, "environment_changed, paused, resumed or note")->required();
  event->add_option("--text", text, "free text (required for a note)");

  CLI::App* status = app.add_subcommand("status", "Participants, how far each got, the last events");
  status->add_option("--db", db, "the study database")->required()->check(CLI::ExistingFile);
  status->add_option("--events", last, "how many of the last events to show");

  CLI::App* exporter = app.add_subcommand("export", "Write everything as CSV (one row per answer, response, event)");
  exporter->add_option("--db", db, "the study database")->required()->check(CLI::ExistingFile);
  exporter->add_option("--out", out, "the output directory")->required();

  CLI::App* analyze = app.add_subcommand("analyze", "Summaries, t-tests, the figures of Figures 5 and 6, REPORT.md");
  analyze->add_option("--db", db, "the study database")->required()->check(CLI::ExistingFile);
  analyze->add_option("--out", out, "the output directory")->required();
  analyze->add_option("--reference", analysis.reference, "compare every condition with this one (default: all pairs)");

  tool::server_options serving;
  CLI::App* serve = app.add_subcommand("serve", "Serve the participant's and the experimenter's pages (docs/study.md)");
  serve->add_option("--db", db, "the study database")->required()->check(CLI::ExistingFile);
  serve->add_option("--host", serving.host, "the address to listen on (default 127.0.0.1: this computer only)");
  serve->add_option("--port", serving.port, "the port (0: any free port)")->check(CLI::Range(0, 65535));
  serve->add_option("--token", serving.token, "the experimenter's token (default: a random one, printed)");

  CLI11_PARSE(app, argc, argv);
  try {
    if (*create) return cmd_new(study_file, db, cache);
    if (*simulate) return cmd_simulate(db, participants, seed, change_batch, likert_noise);
    if (*event) return cmd_event(db, label, kind, text);
    if (*status) return cmd_status(db, last);
    if (*exporter) {
      const tool::study_store store(db);
      tool::write_csv(store.tables(), out);
      std::cout << "wrote " << out << "\n";
      return 0;
    }
    if (*serve) return cmd_serve(db, serving);
    if (*analyze) {
      const tool::study_store store(db);
      tool::analyze(store.tables(), out, analysis);
      std::cout << "wrote " << (std::filesystem::path(out) / "REPORT.md").string() << "\n";
      return 0;
    }
  } catch (const std::exception& e) {
    std::cerr << e.what() << "\n";
    return 1;
  }
  return 1;
}

#pragma once
// `dpb-study serve`: the participant's and the experimenter's pages and their JSON API on a local
// HTTP server (cpp-httplib). docs/study.md, "The server", documents every endpoint.
//
// The server binds 127.0.0.1 unless told otherwise and serves only its own pages (embedded in the
// program) and the study's media files. A participant's page reaches only that participant's
// items, through a random token in its address; the experimenter's endpoints need the experimenter
// token printed at start-up. Every record goes through study_store::record, so the database
// layer's refusals and idempotence hold for every request.

#include "study/store.hpp"

#include <nlohmann/json.hpp>

#include <atomic>
#include <functional>
#include <memory>
#include <mutex>
#include <string>

namespace httplib {
class Server;
}

namespace dpb::study_tool {

struct server_options {
  std::string host = "127.0.0.1";
  int port = 8765;             // 0: any free port
  std::string token;           // the experimenter's token; "" draws a random one
};

class study_server {
 public:
  study_server(study_store& store, server_options options);
  ~study_server();
  study_server(const study_server&) = delete;
  study_server& operator=(const study_server&) = delete;

  // Binds the address; throws store_error naming it when that fails. Returns the port.
  int bind();
  // Serves until stop() (from another thread or a signal handler's thread).
  void listen();
  void stop();

  const std::string& token() const noexcept { return options_.token; }
  const std::string& host() const noexcept { return options_.host; }
  int port() const noexcept { return port_; }

  // The JSON a participant's page gets for their current step (no condition names).
  nlohmann::json step_json(std::size_t participant) const;

 private:
  void routes();

  study_store& store_;
  server_options options_;
  std::unique_ptr<httplib::Server> http_;
  mutable std::mutex mutex_;  // one request at a time touches the store
  int port_ = 0;
};

// A random token of 32 hexadecimal digits (128 bits from std::random_device).
std::string random_token();

}  // namespace dpb::study_tool

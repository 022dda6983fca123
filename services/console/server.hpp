#pragma once
// hexapod-console's HTTP + WebSocket server (Boost.Beast, header-only, from Debian's
// libboost-dev): the page's static files, Debian's browser libraries under /javascript/, and
// the stream on /ws. One I/O thread; nothing here touches DDS. Each WebSocket client has one
// slot for the newest frame: a client that has not yet confirmed ({"type":"seen"}) the frames
// sent to it (at most two in flight) has that frame replaced (dropped), so a slow browser costs
// itself frames, is never more than two frames behind, and never holds anything else up.
// Messages that must arrive (hello, the answers to its commands) queue ahead of frames.
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>

namespace hexapod::console {

struct ServerOptions {
  std::string bind_address = "127.0.0.1";
  int port = 8080;  ///< 0: any free port (port() says which)
  std::string www_dir;
  std::string javascript_dir = "/usr/share/javascript";
  unsigned max_clients = 16;
  bool remote_view = false;  ///< peers off loopback may view without the token
  std::string token;         ///< the session token: commanding needs it
};

/// What the server asks of the console (on the I/O thread, except api).
struct ServerHooks {
  /// The first message to a new WebSocket client (JSON text).
  std::function<std::string(bool can_command)> hello;
  /// A message from a client; the answer to send back to that client only ("" for none).
  std::function<std::string(bool can_command, const std::string& text)> message;
  /// GET /api/<name>?query: a JSON body, or nullopt for 404; std::invalid_argument: 400 with
  /// its text (JSON {"error"}). Called on the server's worker thread, not the I/O thread.
  std::function<std::optional<std::string>(const std::string& name, const std::string& target)> api;
};

struct ServerStats {
  std::uint64_t clients = 0;         ///< WebSocket clients now
  std::uint64_t frames_sent = 0;     ///< frames written, all clients
  std::uint64_t frames_dropped = 0;  ///< frames replaced before they could be written
  std::uint64_t http_requests = 0;
  std::uint64_t refused = 0;  ///< connections refused (access, too many clients)
};

class Server {
 public:
  /// Binds and listens (throws std::runtime_error naming the address and why); serves once
  /// start() runs the I/O thread.
  Server(ServerOptions options, ServerHooks hooks);
  ~Server();  ///< stop()
  Server(const Server&) = delete;
  Server& operator=(const Server&) = delete;

  int port() const;  ///< the port listened on
  void start();
  void stop();
  /// Hands `frame` to every client (the newest replaces one not yet written). Any thread.
  void broadcast(std::shared_ptr<const std::string> frame);
  ServerStats stats() const;

  struct Impl;  // server.cpp (its sessions name it)

 private:
  std::shared_ptr<Impl> impl_;
};

}  // namespace hexapod::console

#include "server.hpp"

#include "console_core.hpp"

#include <spdlog/spdlog.h>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/post.hpp>
#include <boost/asio/thread_pool.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>

#include <deque>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <sstream>
#include <thread>
#include <vector>

namespace hexapod::console {

namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
namespace net = boost::asio;
using tcp = net::ip::tcp;

namespace {

constexpr std::size_t kMaxQueued = 64;  // answers queued for one client
// Frames a client may have unconfirmed: it sends kSeen after it has shown one. Without this the
// kernel's socket buffers (megabytes on loopback) would hold seconds of frames for a page that
// falls behind; with it a slow page gets the newest frame when it is ready, and skips the rest.
constexpr int kMaxInFlight = 2;
constexpr std::string_view kSeen = R"({"type":"seen"})";
constexpr std::size_t kMaxMessage = 64 * 1024;  // a page's command is a few hundred bytes

const char* contentType(const std::string& ext) {
  if (ext == ".html") return "text/html; charset=utf-8";
  if (ext == ".js" || ext == ".mjs") return "text/javascript; charset=utf-8";
  if (ext == ".css") return "text/css; charset=utf-8";
  if (ext == ".json" || ext == ".map") return "application/json";
  if (ext == ".png") return "image/png";
  if (ext == ".svg") return "image/svg+xml";
  return "application/octet-stream";
}

/// The file a request path names under `root`, or nullopt (a ".." segment, not a file).
std::optional<std::filesystem::path> fileUnder(const std::string& root, std::string_view rel) {
  if (rel.find("..") != std::string_view::npos || rel.find('\\') != std::string_view::npos ||
      rel.find('\0') != std::string_view::npos)
    return std::nullopt;
  while (!rel.empty() && rel.front() == '/') rel.remove_prefix(1);
  if (rel.empty()) return std::nullopt;
  std::filesystem::path p = std::filesystem::path(root) / std::string(rel);
  std::error_code ec;
  if (!std::filesystem::is_regular_file(p, ec)) return std::nullopt;
  return p;
}

}  // namespace

struct Server::Impl : std::enable_shared_from_this<Server::Impl> {
  ServerOptions options;
  ServerHooks hooks;
  net::io_context ioc{1};
  net::thread_pool worker{1};  // GET /api/ (the recording browser): off the I/O thread
  tcp::acceptor acceptor{ioc};
  std::thread thread;
  std::atomic<std::uint64_t> clients{0}, frames_sent{0}, frames_dropped{0}, http_requests{0},
      refused{0};

  class WsSession;
  std::vector<std::weak_ptr<WsSession>> sessions;  // I/O thread only

  void accept();
  void broadcast(std::shared_ptr<const std::string> frame);
};

class Server::Impl::WsSession : public std::enable_shared_from_this<WsSession> {
 public:
  WsSession(tcp::socket&& s, std::shared_ptr<Impl> srv, bool can_command)
      : ws_(std::move(s)), srv_(std::move(srv)), can_command_(can_command) {}

  void run(http::request<http::string_body> req) {
    // Each frame goes out when written: no Nagle wait for the peer's ACK of the one before (a
    // client's delayed ACK could hold a frame that follows another closely by up to 40 ms).
    beast::error_code nd;
    beast::get_lowest_layer(ws_).socket().set_option(tcp::no_delay(true), nd);
    ws_.set_option(websocket::stream_base::timeout::suggested(beast::role_type::server));
    ws_.read_message_max(kMaxMessage);
    ws_.async_accept(req, [self = shared_from_this()](beast::error_code ec) {
      if (ec) return self->closed();
      self->srv_->sessions.push_back(self);
      ++self->srv_->clients;
      self->registered_ = true;
      self->queue(std::make_shared<const std::string>(self->srv_->hooks.hello(self->can_command_)));
      self->read();
    });
  }

  void frame(std::shared_ptr<const std::string> f) {
    if (frame_) ++srv_->frames_dropped;  // the client has not taken the previous one
    frame_ = std::move(f);
    write();
  }

 private:
  void queue(std::shared_ptr<const std::string> m) {
    if (urgent_.size() >= kMaxQueued) urgent_.pop_front();
    urgent_.push_back(std::move(m));
    write();
  }

  void read() {
    ws_.async_read(buffer_, [self = shared_from_this()](beast::error_code ec, std::size_t) {
      if (ec) return self->closed();
      const std::string text = beast::buffers_to_string(self->buffer_.data());
      self->buffer_.consume(self->buffer_.size());
      if (text == kSeen) {
        if (self->in_flight_ > 0) --self->in_flight_;
        self->write();
        return self->read();
      }
      std::string answer;
      try {
        answer = self->srv_->hooks.message(self->can_command_, text);
      } catch (const std::exception& e) {
        answer = refusalJson("", e.what()).dump();
      }
      if (!answer.empty()) self->queue(std::make_shared<const std::string>(std::move(answer)));
      self->read();
    });
  }

  void write() {
    if (writing_ || closed_) return;
    if (!urgent_.empty()) {
      current_ = std::move(urgent_.front());
      urgent_.pop_front();
    } else if (frame_ && in_flight_ < kMaxInFlight) {
      current_ = std::move(frame_);
      frame_.reset();
      ++in_flight_;
      ++srv_->frames_sent;
    } else {
      return;
    }
    writing_ = true;
    ws_.text(true);
    ws_.async_write(net::buffer(*current_),
                    [self = shared_from_this()](beast::error_code ec, std::size_t) {
                      self->writing_ = false;
                      self->current_.reset();
                      if (ec) return self->closed();
                      self->write();
                    });
  }

  void closed() {
    if (closed_) return;
    closed_ = true;
    if (registered_) --srv_->clients;
  }

  websocket::stream<beast::tcp_stream> ws_;
  std::shared_ptr<Impl> srv_;
  bool can_command_;
  bool registered_ = false, writing_ = false, closed_ = false;
  int in_flight_ = 0;  // frames sent and not yet confirmed seen
  beast::flat_buffer buffer_;
  std::deque<std::shared_ptr<const std::string>> urgent_;
  std::shared_ptr<const std::string> frame_, current_;
};

namespace {

class HttpSession : public std::enable_shared_from_this<HttpSession> {
 public:
  HttpSession(tcp::socket&& s, std::shared_ptr<Server::Impl> srv)
      : stream_(std::move(s)), srv_(std::move(srv)) {}

  void run() { read(); }

 private:
  void read() {
    req_ = {};
    stream_.expires_after(std::chrono::seconds(30));
    http::async_read(stream_, buffer_, req_,
                     [self = shared_from_this()](beast::error_code ec, std::size_t) {
                       if (ec) return self->shutdown();
                       self->handle();
                     });
  }

  void shutdown() {
    beast::error_code ec;
    stream_.socket().shutdown(tcp::socket::shutdown_send, ec);
  }

  bool loopbackPeer() {
    beast::error_code ec;
    const auto ep = stream_.socket().remote_endpoint(ec);
    if (ec) return false;
    const auto a = ep.address();
    if (a.is_v6() && a.to_v6().is_v4_mapped()) return a.to_v6().to_v4().is_loopback();
    return a.is_loopback();
  }

  template <class Body>
  void send(http::response<Body>&& res) {
    auto sp = std::make_shared<http::response<Body>>(std::move(res));
    sp->set(http::field::server, "hexapod-console");
    sp->set("X-Content-Type-Options", "nosniff");
    sp->set(http::field::cache_control, "no-cache");
    sp->prepare_payload();
    http::async_write(stream_, *sp,
                      [self = shared_from_this(), sp](beast::error_code ec, std::size_t) {
                        if (ec || sp->need_eof()) return self->shutdown();
                        self->read();
                      });
  }

  void text(http::status st, const std::string& body, const char* type = "text/plain") {
    http::response<http::string_body> res{st, req_.version()};
    res.set(http::field::content_type, type);
    res.keep_alive(req_.keep_alive());
    if (req_.method() != http::verb::head) res.body() = body;
    send(std::move(res));
  }

  void handle() {
    ++srv_->http_requests;
    const std::string target(req_.target());
    const std::string path(targetPath(target));
    const auto& o = srv_->options;
    const auto token = queryParam(target, "token");
    const bool can_command = token && tokenEquals(*token, o.token);
    const bool can_view = loopbackPeer() || o.remote_view || can_command;

    if (websocket::is_upgrade(req_)) {
      if (path != "/ws") return text(http::status::not_found, "no such stream\n");
      if (!can_view) {
        ++srv_->refused;
        return text(http::status::forbidden,
                    "viewing from off this host needs the session token (console.url)\n");
      }
      if (srv_->clients >= o.max_clients) {
        ++srv_->refused;
        return text(http::status::service_unavailable, "too many clients\n");
      }
      std::make_shared<Server::Impl::WsSession>(stream_.release_socket(), srv_, can_command)
          ->run(std::move(req_));
      return;
    }
    if (req_.method() != http::verb::get && req_.method() != http::verb::head)
      return text(http::status::method_not_allowed, "GET only\n");
    if (path.rfind("/api/", 0) == 0) {
      if (!can_view) return text(http::status::forbidden, "needs the session token\n");
      if (!srv_->hooks.api) return text(http::status::not_found, "no such API\n");
      // On the worker thread (reading a recording takes seconds; the I/O thread keeps
      // streaming), the answer written back on the I/O thread.
      net::post(srv_->worker, [self = shared_from_this(), name = path.substr(5), target] {
        auto st = http::status::ok;
        std::string body;
        try {
          if (auto b = self->srv_->hooks.api(name, target))
            body = std::move(*b);
          else
            st = http::status::not_found;
        } catch (const std::invalid_argument& e) {
          st = http::status::bad_request;
          body = nlohmann::json{{"error", e.what()}}.dump();
        } catch (const std::exception& e) {
          st = http::status::internal_server_error;
          body = nlohmann::json{{"error", e.what()}}.dump();
        }
        net::post(self->srv_->ioc, [self, st, body = std::move(body)] {
          if (st == http::status::not_found) return self->text(st, "no such API\n");
          self->text(st, body, "application/json");
        });
      });
      return;
    }
    std::optional<std::filesystem::path> file;
    if (path == "/" || path == "/index.html")
      file = fileUnder(o.www_dir, "index.html");
    else if (path.rfind("/javascript/", 0) == 0)
      file = fileUnder(o.javascript_dir, std::string_view(path).substr(12));
    else
      file = fileUnder(o.www_dir, path);
    if (!file) return text(http::status::not_found, "not found: " + path + "\n");
    std::ifstream in(*file, std::ios::binary);
    if (!in) return text(http::status::not_found, "cannot read " + path + "\n");
    std::ostringstream ss;
    ss << in.rdbuf();
    text(http::status::ok, ss.str(), contentType(file->extension().string()));
  }

  beast::tcp_stream stream_;
  std::shared_ptr<Server::Impl> srv_;
  beast::flat_buffer buffer_;
  http::request<http::string_body> req_;
};

}  // namespace

void Server::Impl::accept() {
  acceptor.async_accept([self = shared_from_this()](beast::error_code ec, tcp::socket s) {
    if (ec == net::error::operation_aborted) return;
    if (!ec) std::make_shared<HttpSession>(std::move(s), self)->run();
    self->accept();
  });
}

void Server::Impl::broadcast(std::shared_ptr<const std::string> frame) {
  std::size_t live = 0;
  for (auto& w : sessions) {
    if (auto s = w.lock()) {
      s->frame(frame);
      sessions[live++] = w;
    }
  }
  sessions.resize(live);
}

Server::Server(ServerOptions options, ServerHooks hooks) : impl_(std::make_shared<Impl>()) {
  impl_->options = std::move(options);
  impl_->hooks = std::move(hooks);
  const auto& o = impl_->options;
  beast::error_code ec;
  const auto address = net::ip::make_address(o.bind_address, ec);
  if (ec) throw std::runtime_error("cannot listen on " + o.bind_address + ": not an address");
  const tcp::endpoint ep(address, static_cast<unsigned short>(o.port));
  auto fail = [&](const char* what) {
    throw std::runtime_error("cannot listen on " + o.bind_address + ":" + std::to_string(o.port) +
                             ": " + what + ": " + ec.message());
  };
  impl_->acceptor.open(ep.protocol(), ec);
  if (ec) fail("open");
  impl_->acceptor.set_option(net::socket_base::reuse_address(true), ec);
  impl_->acceptor.bind(ep, ec);
  if (ec) fail("bind");
  impl_->acceptor.listen(net::socket_base::max_listen_connections, ec);
  if (ec) fail("listen");
}

Server::~Server() { stop(); }

int Server::port() const { return impl_->acceptor.local_endpoint().port(); }

void Server::start() {
  impl_->accept();
  impl_->thread = std::thread([impl = impl_] {
    try {
      impl->ioc.run();
    } catch (const std::exception& e) {
      spdlog::error("console server: {}", e.what());
    }
  });
}

void Server::stop() {
  if (!impl_) return;
  impl_->worker.stop();
  impl_->worker.join();
  impl_->ioc.stop();
  if (impl_->thread.joinable()) impl_->thread.join();
}

void Server::broadcast(std::shared_ptr<const std::string> frame) {
  net::post(impl_->ioc, [impl = impl_, f = std::move(frame)] { impl->broadcast(f); });
}

ServerStats Server::stats() const {
  ServerStats s;
  s.clients = impl_->clients;
  s.frames_sent = impl_->frames_sent;
  s.frames_dropped = impl_->frames_dropped;
  s.http_requests = impl_->http_requests;
  s.refused = impl_->refused;
  return s;
}

}  // namespace hexapod::console

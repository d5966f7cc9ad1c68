#include "cli/progress.hpp"

#include <spdlog/spdlog.h>
#include <unistd.h>

#include <cstdio>

namespace pgbench {

bool stderr_is_terminal() { return isatty(fileno(stderr)) != 0; }

Progress::Progress(std::string label, std::size_t jobs, std::int64_t episodes)
    : label_(std::move(label)),
      jobs_(jobs),
      total_episodes_(episodes),
      start_(std::chrono::steady_clock::now()),
      // -q (warnings and errors only) draws no progress line either
      enabled_(stderr_is_terminal() && spdlog::should_log(spdlog::level::info)) {}

double Progress::elapsed_s() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

void Progress::draw() {
  if (!enabled_) return;
  const double t = elapsed_s();
  const auto done = episodes().load();
  const double rate = t > 0.0 ? static_cast<double>(done) / t : 0.0;
  const double eta = rate > 0.0 ? static_cast<double>(total_episodes_ - done) / rate : 0.0;
  std::fprintf(stderr, "\r\033[K%s: %zu/%zu jobs, %lld/%lld episodes, %.0f episodes/s, ETA %.0f s", label_.c_str(),
               jobs_done_.load(), jobs_, static_cast<long long>(done), static_cast<long long>(total_episodes_), rate,
               eta);
  std::fflush(stderr);
}

void LogObserver::done(const std::string& line) { spdlog::info("{}", line); }
void LogObserver::warning(const std::string& line) { spdlog::warn("{}", line); }
void LogObserver::method_log(int repeat, const std::string& line) { spdlog::info("repeat {}: {}", repeat, line); }

void Progress::done(const std::string& line) {
  if (!enabled_) spdlog::info("{}", line);  // on a terminal, the progress line says it
}

void Progress::warning(const std::string& line) {
  if (enabled_) std::fprintf(stderr, "\r\033[K");  // the log line replaces the progress line
  spdlog::warn("{}", line);
}

void Progress::method_log(int repeat, const std::string& line) {
  if (enabled_) std::fprintf(stderr, "\r\033[K");
  spdlog::info("repeat {}: {}", repeat, line);
}

void Progress::finish() {
  if (!enabled_) return;
  draw();
  std::fprintf(stderr, "\n");
}

}  // namespace pgbench

#include "dds/health_reporter.hpp"

#include <algorithm>
#include <cstdio>
#include <sstream>

#include "common/log.hpp"
#include "common/time.hpp"
#include "dds/adapters.hpp"
#include "dds/rejection_reason.hpp"

namespace mapunc::dds {
namespace {

msg::HealthState ToMsg(HealthState s) {
  switch (s) {
    case HealthState::kOk:
      return msg::HEALTH_OK;
    case HealthState::kDegraded:
      return msg::HEALTH_DEGRADED;
    case HealthState::kError:
      break;
  }
  return msg::HEALTH_ERROR;
}

HealthState Worse(HealthState a, HealthState b) {
  return static_cast<int>(a) >= static_cast<int>(b) ? a : b;
}

std::string Clip(const std::string& s, size_t n) { return s.size() <= n ? s : s.substr(0, n); }

float Percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0f;
  const size_t k = std::min(v.size() - 1, static_cast<size_t>(q * (v.size() - 1) + 0.5));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return static_cast<float>(v[k]);
}

}  // namespace

const char* HealthStateName(HealthState s) {
  switch (s) {
    case HealthState::kOk:
      return "OK";
    case HealthState::kDegraded:
      return "DEGRADED";
    case HealthState::kError:
      break;
  }
  return "ERROR";
}

HealthReporter::HealthReporter(Participant& participant, const std::string& service,
                               HealthReporterOptions options)
    : service_(service), options_(options) {
  if (service.empty() || service.size() > kMaxIdLength)
    throw DdsError("health: service name '" + service + "' must have 1.." +
                   std::to_string(kMaxIdLength) + " characters");
  if (options_.period.count() <= 0) throw DdsError("health: period must be positive");
  if (options_.latency_window == 0) options_.latency_window = 1;
  writer_ = participant.CreateWriter<msg::ServiceHealth>(kHealthTopic);
  thread_ = std::thread([this] { Run(); });
}

HealthReporter::~HealthReporter() {
  {
    std::lock_guard<std::mutex> lock(run_mu_);
    stop_ = true;
  }
  run_cv_.notify_all();
  if (thread_.joinable()) thread_.join();
}

void HealthReporter::AddInput(const std::string& topic, double nominal_rate_hz,
                              std::function<EndpointStats()> stats) {
  std::lock_guard<std::mutex> lock(mu_);
  if (inputs_.size() >= kMaxHealthInputs)
    throw DdsError("health: more than " + std::to_string(kMaxHealthInputs) + " inputs");
  Input in;
  in.topic = Clip(topic, kMaxHealthTopicLength);
  in.nominal_rate_hz = nominal_rate_hz;
  in.last_received = stats().received;
  in.last_mono_ns = MonoNowNs();
  in.stats = std::move(stats);
  inputs_.push_back(std::move(in));
}

void HealthReporter::SetOutput(std::function<EndpointStats()> stats, double nominal_rate_hz) {
  std::lock_guard<std::mutex> lock(mu_);
  output_ = std::move(stats);
  output_nominal_hz_ = nominal_rate_hz;
  output_last_published_ = output_().published;
  output_last_mono_ns_ = MonoNowNs();
}

void HealthReporter::NoteError(const std::string& error) {
  last_error_ = Clip(error, kMaxLastErrorLength);
  last_error_mono_ns_ = MonoNowNs();
}

void HealthReporter::CountRejected(const std::string& topic, const std::string& why) {
  std::lock_guard<std::mutex> lock(mu_);
  const std::string reason = RejectionReason(why);
  for (auto& in : inputs_) {
    if (in.topic != topic) continue;
    ++in.rejected;
    // At most the IDL's 16 keys per input; a 17th kind is counted as "other".
    if (in.rejected_by_reason.count(reason) == 0 &&
        in.rejected_by_reason.size() + 1 >= kMaxRejectionReasons)
      ++in.rejected_by_reason["other"];
    else
      ++in.rejected_by_reason[reason];
  }
  NoteError(topic + ": " + why);
}

void HealthReporter::RecordLatency(std::chrono::nanoseconds cycle_time) {
  std::lock_guard<std::mutex> lock(mu_);
  const double ms = static_cast<double>(cycle_time.count()) * 1e-6;
  if (latencies_ms_.size() < options_.latency_window) {
    latencies_ms_.push_back(ms);
  } else {
    latencies_ms_[latency_next_] = ms;
    latency_next_ = (latency_next_ + 1) % latencies_ms_.size();
  }
}

void HealthReporter::SetState(HealthState state, const std::string& reason) {
  std::lock_guard<std::mutex> lock(mu_);
  state_ = state;
  if (!reason.empty()) NoteError(reason);
}

void HealthReporter::SetLastError(const std::string& error) {
  std::lock_guard<std::mutex> lock(mu_);
  NoteError(error);
}

msg::ServiceHealth HealthReporter::BuildReport() {
  std::lock_guard<std::mutex> lock(mu_);
  msg::ServiceHealth h;
  h.header().stamp_ns(WallNowNs());
  h.header().frame_id("");
  h.header().producer(service_);
  h.service(service_);
  HealthState state = state_;
  std::string starving;
  const int64_t now = MonoNowNs();
  for (auto& in : inputs_) {
    const EndpointStats s = in.stats();
    const double dt_s = static_cast<double>(now - in.last_mono_ns) * 1e-9;
    const uint64_t got = s.received - std::min(s.received, in.last_received);
    msg::InputRate r;
    r.topic(in.topic);
    r.rate_hz(dt_s > 0.0 ? static_cast<float>(static_cast<double>(got) / dt_s) : 0.0f);
    r.received(s.received);
    r.deadline_misses(s.deadline_misses);
    r.samples_lost(s.samples_lost + s.dropped_queue_full);
    r.rejected(in.rejected);
    for (const auto& [reason, n] : in.rejected_by_reason) {
      msg::RejectionCount rc;
      rc.reason(reason);
      rc.count(n);
      r.rejected_by_reason().push_back(rc);
    }
    h.inputs().push_back(r);
    if (in.nominal_rate_hz > 0.0 && got == 0) {
      state = Worse(state, HealthState::kDegraded);
      if (starving.empty()) starving = "no samples on " + in.topic;
    }
    in.last_received = s.received;
    in.last_mono_ns = now;
  }
  if (output_) {
    const EndpointStats o = output_();
    h.outputs_published(o.published);
    h.deadline_misses(o.deadline_misses);
    // What the service produces, not only what it is fed: a stalled or slow
    // output is DEGRADED even while every input flows.
    const double dt_s = static_cast<double>(now - output_last_mono_ns_) * 1e-9;
    if (output_nominal_hz_ > 0.0 && dt_s >= 0.5) {
      const double rate =
          static_cast<double>(o.published - std::min(o.published, output_last_published_)) / dt_s;
      if (rate < 0.5 * output_nominal_hz_) {
        state = Worse(state, HealthState::kDegraded);
        if (starving.empty()) {
          char why[96];
          std::snprintf(why, sizeof(why), "output at %.1f Hz (nominal %.1f Hz)", rate,
                        output_nominal_hz_);
          starving = why;
        }
      }
      output_last_published_ = o.published;
      output_last_mono_ns_ = now;
    }
  }
  // An error that has passed is not the service's state any more.
  if (state_ == HealthState::kOk && !last_error_.empty() &&
      now - last_error_mono_ns_ >
          std::chrono::duration_cast<std::chrono::nanoseconds>(options_.error_hold).count())
    last_error_.clear();
  h.latency_p50_ms(Percentile(latencies_ms_, 0.50));
  h.latency_p99_ms(Percentile(latencies_ms_, 0.99));
  h.state(ToMsg(state));
  h.last_error(state != state_ && !starving.empty() ? Clip(starving, kMaxLastErrorLength)
                                                    : last_error_);
  return h;
}

EndpointStats HealthReporter::WriterStats() const { return writer_->Stats(); }

void HealthReporter::LogLine(const msg::ServiceHealth& h) {
  static const char* const kNames[] = {"OK", "DEGRADED", "ERROR"};
  std::ostringstream os;
  os << kNames[std::min<uint32_t>(h.state(), 2)];
  for (const auto& in : h.inputs()) {
    char rate[32];
    std::snprintf(rate, sizeof(rate), "%.1f", in.rate_hz());
    os << " | " << in.topic().c_str() << " " << rate << " Hz";
    if (in.deadline_misses() > 0) os << " miss " << in.deadline_misses();
    if (in.samples_lost() > 0) os << " lost " << in.samples_lost();
    if (in.rejected() > 0) {
      os << " rejected " << in.rejected() << " (";
      for (size_t k = 0; k < in.rejected_by_reason().size(); ++k)
        os << (k ? ", " : "") << in.rejected_by_reason()[k].reason().c_str() << " "
           << in.rejected_by_reason()[k].count();
      os << ")";
    }
  }
  char lat[64];
  std::snprintf(lat, sizeof(lat), " | out %llu, p50 %.1f ms, p99 %.1f ms",
                static_cast<unsigned long long>(h.outputs_published()), h.latency_p50_ms(),
                h.latency_p99_ms());
  os << lat;
  if (h.last_error().size() > 0) os << " | last error: " << h.last_error().c_str();
  LOG_INFO(service_, os.str());
}

void HealthReporter::Run() {
  auto next_log = std::chrono::steady_clock::now() + options_.log_every;
  for (;;) {
    {
      std::unique_lock<std::mutex> lock(run_mu_);
      if (run_cv_.wait_for(lock, options_.period, [this] { return stop_; })) return;
    }
    msg::ServiceHealth h = BuildReport();
    writer_->Write(h);
    if (options_.log_every.count() > 0 && std::chrono::steady_clock::now() >= next_log) {
      LogLine(h);
      next_log = std::chrono::steady_clock::now() + options_.log_every;
    }
  }
}

}  // namespace mapunc::dds

// Offline replay and diagnosis of a match's self-localisation (docs/localisation.md).
//
// A match run with QS_LOCALISER_TRACE=DIR leaves one trace per robot (the localiser's
// inputs: seed, resets, odometry, sightings; and its estimates). This tool matches each
// trace with the recording's vision reports of one robot (by the reported distances),
// so that every corrected frame gets its capture time, and with it the ground truth. Then:
//  - diagnosis: the sightings' bearing and range errors against the truth (beacons whole /
//    cut by the image edge, goals), the head pan the strategy used against the pan at
//    capture, the odometry against the true motion between frames (blocked robots), how
//    long robots go without a landmark;
//  - replay: runs the SelfLocaliser of this build on the same inputs (params overridable)
//    and gives the error at every corrected frame; `--check` first verifies that
//    replaying with the trace's own filter reproduces its estimates.
// It is a tool: it reads ground truth, which no robot may do.
//
// Usage: localisation_replay LOG TRACE_DIR [name=value ...] (LocalisationParams fields)
//        [--dump CSV] [--diagnose] [--frames-of ROBOT]
// Bad flags, parameters or files: one line on stderr, exit 2.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "common/dds/cdr.hpp"
#include "common/dds/convert.hpp"
#include "common/model/field_model.hpp"
#include "common/recording/log_reader.hpp"
#include "common/util/cli.hpp"
#include "common/util/stats.hpp"
#include "services/robot/strategy/self_localiser.hpp"

namespace qs::strategy {
namespace {

struct Truth {
  double t = 0;  // s, the tick's simulated time (tick * period), as capture times count
  std::map<RobotKey, Pose2> robots;
};

struct Object {
  int label = 0, beacon = 0;
  float azimuth = 0, distance = 0;
  int x0 = 0, x1 = 0;
};

struct Report {
  double capture = 0;  // s
  std::vector<Object> objects;
  std::vector<float> key;  // sorted distances of beacons and goals
};

struct Event {
  char kind = 0;
  std::vector<double> v;
  std::vector<LandmarkSighting> sightings;
};

struct Trace {
  uint64_t seed = 0;
  std::vector<Event> events;
};

double quant(const std::vector<double>& v, double q) {
  return v.empty() ? NAN : qs::quantile_of(v, q);
}

Trace read_trace(const std::string& path) {
  Trace t;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream s(line);
    Event e;
    s >> e.kind;
    if (e.kind == 'S') {
      s >> t.seed;
      continue;
    }
    if (e.kind == 'C') {
      size_t n = 0;
      s >> n;
      for (size_t i = 0; i < n; ++i) {
        LandmarkSighting l;
        double lx, ly, cx, cy;
        s >> lx >> ly >> cx >> cy >> l.bearing >> l.range >> l.half_width;
        l.p_FieldLandmark = {lx, ly};
        l.p_BodyCamera = {cx, cy};
        e.sightings.push_back(l);
      }
      if (!s) break;  // a line cut short: the process ended while writing
    } else {
      double x;
      while (s >> x) e.v.push_back(x);
    }
    t.events.push_back(std::move(e));
  }
  return t;
}

std::vector<float> key_of(const std::vector<LandmarkSighting>& s) {
  std::vector<float> k;
  for (const auto& l : s) k.push_back(static_cast<float>(l.range));
  std::sort(k.begin(), k.end());
  return k;
}

const Pose2* truth_at(const std::vector<Truth>& truth, double t, const RobotKey& r) {
  auto it = std::lower_bound(truth.begin(), truth.end(), t,
                             [](const Truth& a, double b) { return a.t < b; });
  if (it == truth.end()) return nullptr;
  if (it != truth.begin() && std::abs(std::prev(it)->t - t) < std::abs(it->t - t)) --it;
  if (std::abs(it->t - t) > 0.015) return nullptr;
  auto f = it->robots.find(r);
  return f == it->robots.end() ? nullptr : &f->second;
}

void set_param(LocalisationParams& p, const std::string& name, double v) {
#define QS_P(f)                          \
  if (name == #f) {                      \
    p.f = static_cast<decltype(p.f)>(v); \
    return;                              \
  }
  QS_P(particles);
  QS_P(bearing_sigma);
  QS_P(log_range_sigma);
  QS_P(outlier_weight);
  QS_P(xy_var_per_m);
  QS_P(theta_var_per_rad);
  QS_P(theta_var_per_m);
  QS_P(frame_noise_xy);
  QS_P(frame_noise_theta);
  QS_P(jitter_xy);
  QS_P(jitter_theta);
  QS_P(reset_below);
  QS_P(drop_ratio);
  QS_P(alpha_slow);
  QS_P(alpha_fast);
  QS_P(max_reset_fraction);
  QS_P(cluster_radius);
  QS_P(blocked_share);
  QS_P(blocked_max_scale);
  QS_P(free_scale_sigma);
  QS_P(free_scale_mean);
  QS_P(scale_switch_per_m);
  QS_P(range_outlier_weight);
  QS_P(log_range_sigma_long);
  QS_P(goal_log_range_sigma_long);
  QS_P(long_range_share);
#ifdef QS_LOCALISER_EXTRA_PARAMS
  QS_LOCALISER_EXTRA_PARAMS
#endif
#undef QS_P
  throw std::invalid_argument("unknown parameter '" + name + "'");
}

struct Options {
  LocalisationParams params;
  std::string dump;       // CSV of every corrected frame, if given
  bool diagnose = false;  // print the diagnosis
  std::string verbose;    // a robot's name: print its frames
};

// The name=value arguments into the localiser's parameters; throws std::invalid_argument.
void set_params(Options& o, const std::vector<std::string>& assignments) {
  for (const std::string& a : assignments) {
    const size_t eq = a.find('=');
    char* end = nullptr;
    const double v = eq == std::string::npos ? 0 : std::strtod(a.c_str() + eq + 1, &end);
    if (eq == std::string::npos || end == a.c_str() + eq + 1 || *end != '\0')
      throw std::invalid_argument("'" + a + "': must be name=value with a number");
    set_param(o.params, a.substr(0, eq), v);
  }
}

constexpr double kTickS = 0.01;  // s, the default match's control period

// What the tool takes from the recording: truth, vision reports, head pan, game phase.
struct Recording {
  std::vector<Truth> truth;                            // by time
  std::map<RobotKey, std::vector<Report>> reports;     // by capture time
  std::map<RobotKey, std::map<uint32_t, float>> pans;  // by tick
  std::map<uint32_t, bool> playing;                    // by tick of each game state

  bool is_playing(double t) const {
    auto it = playing.upper_bound(static_cast<uint32_t>(std::lround(t / kTickS)));
    return it != playing.begin() && std::prev(it)->second;
  }
  const std::map<uint32_t, float>& pans_of(const RobotKey& robot) const {
    static const std::map<uint32_t, float> kNone;
    const auto it = pans.find(robot);
    return it == pans.end() ? kNone : it->second;
  }
};

Truth truth_of(const qs_msg_GroundTruth& gt) {
  Truth t;
  t.t = gt.tick * kTickS;
  for (uint32_t i = 0; i < gt.robots._length; ++i) {
    const auto& r = gt.robots._buffer[i];
    const auto& q = r.trunk.orientation;
    t.robots[dds::from_msg(r.robot)] =
        Pose2{r.trunk.position.x, r.trunk.position.y,
              std::atan2(2 * (q.w * q.z + q.x * q.y), 1 - 2 * (q.y * q.y + q.z * q.z))};
  }
  return t;
}

Report report_of(const qs_msg_VisionReport& vr) {
  Report r;
  r.capture = static_cast<double>(vr.capture_ns) * 1e-9;
  for (uint32_t i = 0; i < vr.objects._length; ++i) {
    const auto& o = vr.objects._buffer[i];
    r.objects.push_back(
        {static_cast<int>(o.label), o.beacon_id, o.azimuth, o.distance, o.bbox.x0, o.bbox.x1});
    if (o.label == qs_msg_OBJ_BEACON || o.label == qs_msg_OBJ_GOAL_YELLOW ||
        o.label == qs_msg_OBJ_GOAL_BLUE)
      r.key.push_back(o.distance);
  }
  std::sort(r.key.begin(), r.key.end());
  return r;
}

Recording read_recording(const std::string& path) {
  recording::LogReader log(path);
  std::map<int64_t, std::string> topic_of;
  for (const auto& s : log.streams()) topic_of[s.id] = s.topic;
  Recording rec;
  dds::Decoded<qs_msg_GroundTruth> gt;
  dds::Decoded<qs_msg_VisionReport> vr;
  dds::Decoded<qs_msg_BodySensors> bs;
  dds::Decoded<qs_msg_GameState> gs;
  log.for_each_of(
      {topics::kGroundTruth, topics::kVisionReport, topics::kBodySensors, topics::kGameState},
      [&](const recording::LoggedSample& s) {
        const std::string& topic = topic_of[s.stream];
        if (topic == topics::kGroundTruth && gt.decode(s.cdr, s.size)) {
          rec.truth.push_back(truth_of(*gt));
        } else if (topic == topics::kVisionReport && vr.decode(s.cdr, s.size)) {
          rec.reports[dds::from_msg(vr->robot)].push_back(report_of(*vr));
        } else if (topic == topics::kBodySensors && bs.decode(s.cdr, s.size)) {
          rec.pans[dds::from_msg(bs->robot)][bs->tick] = bs->head_pan;
        } else if (topic == topics::kGameState && gs.decode(s.cdr, s.size)) {
          rec.playing[gs->tick] = gs->phase == qs_msg_PHASE_PLAYING;
        }
        return true;
      });
  std::sort(rec.truth.begin(), rec.truth.end(),
            [](const Truth& a, const Truth& b) { return a.t < b.t; });
  for (auto& [k, v] : rec.reports)
    std::sort(v.begin(), v.end(),
              [](const Report& a, const Report& b) { return a.capture < b.capture; });
  spdlog::info(
      "localisation_replay: {} truth samples, tick {:.4f} s, {} robots with vision reports",
      rec.truth.size(), kTickS, rec.reports.size());
  return rec;
}

// Which robot a trace is: the one whose reports hold the most of the first corrected
// frames' distances in order (the range tables quantise: one frame alone is ambiguous).
const RobotKey* match_robot(const Trace& trace,
                            const std::map<RobotKey, std::vector<Report>>& reports) {
  const RobotKey* robot = nullptr;
  size_t best = 0;
  for (const auto& [key, rs] : reports) {
    size_t ri = 0, matched = 0, tried = 0;
    for (const auto& e : trace.events) {
      if (e.kind != 'C') continue;
      if (++tried > 200) break;
      const auto k = key_of(e.sightings);
      size_t j = ri;
      while (j < rs.size() && rs[j].key != k) ++j;
      if (j < rs.size() && j - ri < 400) {
        ++matched;
        ri = j + 1;
      }
    }
    if (matched > best) {
      best = matched;
      robot = &key;
    }
  }
  return robot;
}

// Position and heading errors at the corrected frames in play.
struct Errors {
  std::vector<double> err, head;  // m, rad
  size_t within = 0, n = 0;       // frames within 2 sigma, frames

  void add(const Errors& o) {
    err.insert(err.end(), o.err.begin(), o.err.end());
    head.insert(head.end(), o.head.begin(), o.head.end());
    within += o.within;
    n += o.n;
  }
  // One line without its end: who, frames, quantiles, 2-sigma share.
  void print(const std::string& who) const {
    std::printf(
        "%-8s frames %5zu  err p50 %.3f p90 %.3f p95 %.3f  head p50 %.1f p90 %.1f deg  in 2 sigma "
        "%.0f%%",
        who.c_str(), n, quant(err, 0.5), quant(err, 0.9), quant(err, 0.95),
        quant(head, 0.5) * 180 / std::numbers::pi, quant(head, 0.9) * 180 / std::numbers::pi,
        n ? 100.0 * static_cast<double>(within) / static_cast<double>(n) : 0.0);
  }
};

// The sightings, odometry and blind stretches of all robots against the truth.
struct Diagnosis {
  std::vector<double> b_err_whole, b_err_cut, g_err, r_err_whole, r_err_cut, r_err_goal, pan_diff;
  std::vector<double> odo_ratio;
  size_t windows = 0, blocked = 0;
  std::vector<double> blind_s;

  // Blind stretches: time between frames with a landmark, in play.
  void add_blind(const std::vector<Report>& rs, const Recording& rec) {
    double last = -1;
    for (const auto& r : rs) {
      if (!rec.is_playing(r.capture)) {
        last = -1;
        continue;
      }
      if (r.key.empty()) continue;
      if (last >= 0) blind_s.push_back(r.capture - last);
      last = r.capture;
    }
  }

  // The sightings of one frame against the truth (bearing from the used head pan, as the
  // strategy did); pans: the robot's head pan by tick.
  void add_sightings(const Event& e, const Report& r, const Pose2& t,
                     const std::map<uint32_t, float>& pans) {
    const uint32_t tick = static_cast<uint32_t>(std::lround(r.capture / kTickS));
    auto pit = pans.find(tick);
    for (size_t i = 0; i < e.sightings.size(); ++i) {
      const LandmarkSighting& s = e.sightings[i];
      const Object* obj = nullptr;
      for (const auto& o : r.objects)
        if (static_cast<float>(s.range) == o.distance) obj = &o;
      if (!obj) continue;
      const double used_pan = wrap_angle(s.bearing - obj->azimuth);
      if (pit != pans.end()) pan_diff.push_back(wrap_angle(used_pan - pit->second));
      // camera at the truth with the pan at capture if known
      const double pan = pit != pans.end() ? pit->second : used_pan;
      const Eigen::Vector2d cam_body = s.p_BodyCamera;  // as used
      const Eigen::Vector2d cam = Eigen::Vector2d(t.x, t.y) + rotated(cam_body, t.theta);
      const Eigen::Vector2d v = s.p_FieldLandmark - cam;
      const double true_bearing = wrap_angle(std::atan2(v.y(), v.x()) - t.theta);
      const double be = wrap_angle(wrap_angle(obj->azimuth + pan) - true_bearing);
      const double re = std::log(s.range / v.norm());
      const bool cut = obj->x0 <= 0 || obj->x1 >= 159;
      if (s.half_width > 0) {
        g_err.push_back(std::abs(be));
        r_err_goal.push_back(std::abs(re));
      } else if (cut) {
        b_err_cut.push_back(std::abs(be));
        r_err_cut.push_back(std::abs(re));
      } else {
        b_err_whole.push_back(std::abs(be));
        r_err_whole.push_back(std::abs(re));
      }
    }
  }

  void print() const {
    const auto row = [](const char* what, const std::vector<double>& v, double scale) {
      std::printf("  %-34s n %6zu  p50 %.3f  p90 %.3f  p95 %.3f\n", what, v.size(),
                  scale * quant(v, 0.5), scale * quant(v, 0.9), scale * quant(v, 0.95));
    };
    std::printf("diagnosis (sightings against the truth at capture):\n");
    row("bearing err, whole beacons (deg)", b_err_whole, 180 / std::numbers::pi);
    row("bearing err, cut beacons (deg)", b_err_cut, 180 / std::numbers::pi);
    row("bearing err, goals (deg)", g_err, 180 / std::numbers::pi);
    row("|ln range err|, whole beacons", r_err_whole, 1);
    row("|ln range err|, cut beacons", r_err_cut, 1);
    row("|ln range err|, goals", r_err_goal, 1);
    std::vector<double> pd;
    for (double d : pan_diff) pd.push_back(std::abs(d));
    row("|pan used - pan at capture| (deg)", pd, 180 / std::numbers::pi);
    row("true/odometry travel over 1 s", odo_ratio, 1);
    std::printf(
        "  1 s windows with odometry > 2 cm: %zu, true travel < 30%% of it: %zu (%.0f%%)\n",
        windows, blocked,
        windows ? 100.0 * static_cast<double>(blocked) / static_cast<double>(windows) : 0.0);
    row("time between landmark frames (s)", blind_s, 1);
    size_t long_blind = 0;
    double blind_total = 0;
    for (double b : blind_s)
      if (b > 2) {
        ++long_blind;
        blind_total += b;
      }
    std::printf("  gaps > 2 s without a landmark: %zu, %.0f s in all\n", long_blind, blind_total);
  }
};

// Replays one robot's trace through the SelfLocaliser of this build: the errors at its
// corrected frames, the odometry windows and sightings into the diagnosis, a CSV row per
// matched frame, the frames of the verbose robot on stdout.
class TraceReplay {
 public:
  TraceReplay(const Options& opt, const Recording& rec, const model::FieldModel& field,
              const Trace& trace, const RobotKey& robot, Diagnosis& diag, std::FILE* csv)
      : opt_(opt),
        rec_(rec),
        trace_(trace),
        robot_(robot),
        rs_(rec.reports.at(robot)),
        diag_(diag),
        csv_(csv),
        loc_(field, opt.params, trace.seed),
        traced_blind_(std::any_of(trace.events.begin(), trace.events.end(),
                                  [](const Event& e) { return e.kind == 'B'; })) {}

  void run() {
    for (const auto& e : trace_.events) {
      if (e.kind == 'B') {
        loc_.correct({});
      } else if (e.kind == 'U') {
        if (first_reset_) {
          first_reset_ = false;
          continue;
        }
        loc_.reset_uniform(e.v[0], e.v[1], e.v[2], e.v[3], e.v[4], e.v[5]);
        has_prev_truth_ = false;
      } else if (e.kind == 'A') {
        loc_.reset_around(Pose2{e.v[0], e.v[1], e.v[2]}, e.v[3], e.v[4]);
      } else if (e.kind == 'P') {
        const Odometry o{e.v[0], e.v[1], e.v[2]};
        loc_.predict(o);
        odo_travel_ += std::hypot(o.dx, o.dy);
      } else if (e.kind == 'C') {
        correct(e);
      } else if (e.kind == 'E') {
        ++compared_;
        const Pose2 est = loc_.estimate();
        if (std::abs(est.x - e.v[0]) < 1e-6 && std::abs(est.y - e.v[1]) < 1e-6) ++same_;
      }
    }
  }
  const Errors& errors() const { return errors_; }
  size_t same() const { return same_; }          // estimates equal to the traced ones
  size_t compared() const { return compared_; }  // traced estimates

 private:
  void correct(const Event& e) {
    const auto k = key_of(e.sightings);
    // the report of this frame: the next one with these distances (within 400 frames)
    size_t j = ri_;
    while (j < rs_.size() && j - ri_ < 400 && rs_[j].key != k) ++j;
    if (j >= rs_.size() || rs_[j].key != k) {
      loc_.correct(e.sightings);
      return;
    }
    // frames between: those without landmarks are blind frames for the localiser
    if (!traced_blind_ && ri_ > 0)
      for (size_t b = ri_; b < j; ++b)
        if (rs_[b].key.empty()) loc_.correct({});
    ri_ = j;
    const Report& r = rs_[ri_++];
    loc_.correct(e.sightings);
    const Pose2* t = truth_at(rec_.truth, r.capture, robot_);
    if (!t) return;
    const Pose2 est = loc_.estimate();
    const double pe = std::hypot(est.x - t->x, est.y - t->y);
    const double he = std::abs(wrap_angle(est.theta - t->theta));
    const double trace_err = NAN;
    if (!opt_.verbose.empty() && robot_.name() == opt_.verbose) print_frame(e, r, *t, est, pe);
    if (opt_.diagnose) diag_.add_sightings(e, r, *t, rec_.pans_of(robot_));
    const double true_travel = odometry_window(r, *t);
    if (rec_.is_playing(r.capture)) {
      errors_.err.push_back(pe);
      errors_.head.push_back(he);
      ++errors_.n;
      errors_.within += pe <= 2 * loc_.sigma();
    }
    if (csv_)
      std::fprintf(csv_, "%s,%.3f,%.4f,%.4f,%.4f,%zu,%.4f,%.4f,%.4f\n", robot_.name().c_str(),
                   r.capture, pe, he, loc_.sigma(), e.sightings.size(), trace_err, odo_travel_,
                   true_travel);
  }

  void print_frame(const Event& e, const Report& r, const Pose2& t, const Pose2& est,
                   double pe) const {
    std::printf("t %7.2f err %.3f sigma %.3f est (%.2f %.2f %.2f) true (%.2f %.2f %.2f) |",
                r.capture, pe, loc_.sigma(), est.x, est.y, est.theta, t.x, t.y, t.theta);
    for (const LandmarkSighting& s : e.sightings) {
      const Eigen::Vector2d cam = Eigen::Vector2d(t.x, t.y) + rotated(s.p_BodyCamera, t.theta);
      const Eigen::Vector2d v = s.p_FieldLandmark - cam;
      std::printf(" %s(%.1f,%.1f) b %.2f/%.2f r %.2f/%.2f", s.half_width > 0 ? "G" : "B",
                  s.p_FieldLandmark.x(), s.p_FieldLandmark.y(), s.bearing,
                  wrap_angle(std::atan2(v.y(), v.x()) - t.theta), s.range, v.norm());
    }
    std::printf("\n");
  }

  // Odometry against truth between corrected frames (over about a second: the true
  // displacement against the odometry's path). Returns the true travel of a window that
  // closes at this frame, else NaN.
  double odometry_window(const Report& r, const Pose2& t) {
    double true_travel = NAN;
    if (!has_prev_truth_ || r.capture - prev_t_ > 2.0) {
      start_window(r, t);
    } else if (r.capture - prev_t_ >= 1.0) {
      true_travel = std::hypot(t.x - prev_truth_.x, t.y - prev_truth_.y);
      if (odo_travel_ > 0.02 && rec_.is_playing(r.capture)) {
        ++diag_.windows;
        diag_.odo_ratio.push_back(true_travel / odo_travel_);
        if (true_travel < 0.3 * odo_travel_) ++diag_.blocked;
      }
      start_window(r, t);
    }
    return true_travel;
  }
  void start_window(const Report& r, const Pose2& t) {
    has_prev_truth_ = true;
    prev_truth_ = t;
    prev_t_ = r.capture;
    odo_travel_ = 0;
  }

  const Options& opt_;
  const Recording& rec_;
  const Trace& trace_;
  const RobotKey& robot_;
  const std::vector<Report>& rs_;  // the robot's reports
  Diagnosis& diag_;
  std::FILE* csv_;
  SelfLocaliser loc_;
  const bool traced_blind_;  // the trace holds its blind frames ('B')
  bool first_reset_ = true;  // the first uniform reset is the localiser's construction
  size_t ri_ = 0;            // the next report to match
  Errors errors_;
  size_t same_ = 0, compared_ = 0;
  double odo_travel_ = 0;  // m, odometry's path since the window's start
  bool has_prev_truth_ = false;
  Pose2 prev_truth_;  // the truth at the window's start
  double prev_t_ = -1;
};

// Replays every trace in dir, prints a line per robot; the errors of all robots.
Errors replay_traces(const Options& opt, const Recording& rec, const char* dir, Diagnosis& diag) {
  const model::FieldModel field = model::default_field_model();
  std::FILE* csv = opt.dump.empty() ? nullptr : std::fopen(opt.dump.c_str(), "w");
  if (csv)
    std::fprintf(csv, "robot,t,err,head_err,sigma,n_sightings,trace_err,odo_travel,true_travel\n");
  Errors all;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    const Trace trace = read_trace(entry.path().string());
    const RobotKey* robot = match_robot(trace, rec.reports);
    if (!robot) {
      spdlog::warn("localisation_replay: {}: no robot matches", entry.path().string());
      continue;
    }
    diag.add_blind(rec.reports.at(*robot), rec);
    TraceReplay replay(opt, rec, field, trace, *robot, diag, csv);
    replay.run();
    replay.errors().print(robot->name());
    std::printf("  (estimates as traced: %zu/%zu)\n", replay.same(), replay.compared());
    all.add(replay.errors());
  }
  if (csv) std::fclose(csv);
  return all;
}

int run(int argc, char** argv) {
  CLI::App app{"localisation_replay: a match's self-localisation traces replayed and diagnosed"};
  Options opt;
  std::string log, traces;
  std::vector<std::string> assignments;
  app.add_option("log", log, "the match's recording")->required();
  app.add_option("traces", traces, "the folder of its QS_LOCALISER_TRACE traces")->required();
  app.add_option("params", assignments, "name=value: LocalisationParams fields to override");
  app.add_option("--dump", opt.dump, "CSV of every corrected frame");
  app.add_flag("--diagnose", opt.diagnose, "print the diagnosis of the sightings and odometry");
  app.add_option("--frames-of", opt.verbose, "a robot (red/1) whose frames are printed");
  if (const auto rc = util::parse_flags(app, argc, argv, "localisation_replay")) return *rc;
  Recording rec;
  try {
    set_params(opt, assignments);
    if (!std::filesystem::is_directory(traces))
      throw std::invalid_argument(traces + ": no such folder");
    rec = read_recording(log);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "localisation_replay: %s\n", e.what());
    return 2;
  }
  Diagnosis diag;
  replay_traces(opt, rec, traces.c_str(), diag).print("all");
  std::printf("\n");
  if (opt.diagnose) diag.print();
  return 0;
}

}  // namespace
}  // namespace qs::strategy

int main(int argc, char** argv) { return qs::strategy::run(argc, argv); }

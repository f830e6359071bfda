// grapple_introspect: message <-> JSON round trips, YAML text, --field selection, hz statistics.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <yaml-cpp/yaml.h>

#include "grapple/monitor/field.hpp"
#include "grapple/monitor/json.hpp"
#include "grapple/monitor/rate.hpp"
#include "grapple/monitor/topic_table.hpp"
#include "grapple/monitor/yaml.hpp"


namespace grapple::monitor {
namespace {

using json = Json;

// Distinct, non-default values in every field so a dropped or swapped field shows.
struct Filler {
  double next = 0.125;
  std::uint64_t n = 7;
  double d() { return next += 1.0625; }
  std::uint64_t u() { return n += 3; }
  msg::Vec3 v3() { return {d(), d(), d()}; }
  msg::Quat q() { return {d(), d(), d(), d()}; }
  std::vector<double> vec(int k) {
    std::vector<double> v;
    for (int i = 0; i < k; ++i) v.push_back(d());
    return v;
  }
  msg::Header header(const char* who) { return {u(), d(), who, u()}; }
  msg::Pose pose() { return {v3(), q()}; }
  msg::Twist twist() { return {v3(), v3()}; }
};

msg::RobotState robotState(Filler& f) {
  msg::RobotState s;
  s.header = f.header("plant/1");
  s.base_pose_I = f.pose();
  s.base_twist_I = f.twist();
  s.q_rad = f.vec(7);
  s.qd_rad_s = f.vec(7);
  s.tau_applied_Nm = f.vec(7);
  s.at_limit = {0, 1, 0, 0, 1, 0, 0};
  s.ee_pose_I = f.pose();
  s.ee_twist_I = f.twist();
  s.system_com_I_m = f.v3();
  s.linear_momentum_I_Ns = f.v3();
  s.angular_momentum_I_Nms = f.v3();
  return s;
}

msg::TargetState targetState(Filler& f) {
  return {f.header("plant"), f.pose(), f.twist(), f.pose(), f.twist(), f.v3(), true};
}

template <class T>
void expectRoundTrip(const T& original) {
  const json j = toJson(original);
  const json reparsed = json::parse(j.dump());  // through text, as the logger stores it
  const T back = fromJsonAs<T>(reparsed);
  EXPECT_TRUE(back == original) << j.dump();  // messages.hpp: memberwise, exact
}

TEST(Json, RoundTripEveryMessageType) {
  Filler f;
  expectRoundTrip(msg::Clock{f.header("plant"), f.d(), msg::ClockMode::kRealtime, f.d(), f.d()});
  expectRoundTrip(robotState(f));
  expectRoundTrip(targetState(f));
  expectRoundTrip(msg::ActuatorCommand{f.header("controller"), msg::CommandMode::kSafe, f.v3(),
                                       f.v3(), f.vec(7), f.u(), f.u()});
  expectRoundTrip(msg::ContactEvent{f.header("plant"), 3, true, f.d(), f.d(), f.v3(), f.v3(),
                                    f.d(), f.d(), f.d(), f.d(), f.d()});
  expectRoundTrip(msg::ContactTrace{f.header("plant"), 4, f.d(), f.d(), f.d(), f.d(), true, false,
                                    f.vec(5), f.vec(5), f.vec(5), f.vec(5)});
  expectRoundTrip(msg::ContactTrace{});  // empty sequences
  expectRoundTrip(msg::CaptureEvent{f.header("plant"), 2, f.d(), robotState(f), targetState(f),
                                    f.pose()});
  expectRoundTrip(msg::CapturePlan{f.header("capture-planner"), f.u(), msg::TaskMode::kPose,
                                   f.d(), 7, f.vec(3), f.vec(21), f.vec(21), f.vec(21), f.d(),
                                   f.vec(7), f.pose(), f.d(), f.d(), f.vec(7), f.d(), f.d()});
  expectRoundTrip(msg::DetumblePlan{f.header("detumbler"), f.u(), 4, 5, f.vec(18), f.v3(), f.d(),
                                    f.d(), f.d(), 200, 150, f.d(), "no admissible path"});
  expectRoundTrip(msg::MissionStatus{f.header("controller"), msg::Phase::kDetumbling,
                                     "latched: rates falling", f.d(), f.d()});
}

TEST(Json, UInt64SurvivesExactly) {
  msg::Header h{std::numeric_limits<std::uint64_t>::max(), 0.0, "x", (1ULL << 53) + 1};
  const msg::Header back = fromJsonAs<msg::Header>(json::parse(toJson(h).dump()));
  EXPECT_EQ(back.step, h.step);
  EXPECT_EQ(back.seq, h.seq);
}

TEST(Json, ShapeIsReadable) {
  msg::MissionStatus s;
  s.phase = msg::Phase::kApproach;
  s.header.writer_id = "controller";
  const json j = toJson(s);
  EXPECT_EQ(j.at("phase"), "APPROACH");
  EXPECT_EQ(j.at("header").at("writer_id"), "controller");
  msg::RobotState r;
  r.base_pose_I.orientation = {0.5, 0.5, -0.5, 0.5};
  r.q_rad = {0.1, 0.2, 0.3};
  const json jr = toJson(r);
  EXPECT_EQ(jr.at("base_pose_I").at("orientation"), json::parse("[0.5,0.5,-0.5,0.5]"));
  EXPECT_EQ(jr.at("q_rad").size(), 3u);
  EXPECT_EQ(toJson(msg::ActuatorCommand{}).at("mode"), "TORQUE");
  EXPECT_EQ(toJson(msg::Clock{}).at("mode"), "LOCKSTEP");
  EXPECT_EQ(toJson(msg::CapturePlan{}).at("task"), "POSITION");
  // Top-level keys of RobotState in the struct's order.
  std::vector<std::string> keys;
  for (const auto& [k, v] : jr.items()) keys.push_back(k);
  EXPECT_EQ(keys.size(), 12u);
}

TEST(Json, EnumNamesBothWays) {
  for (int i = 0; i <= 8; ++i) {
    const auto p = static_cast<msg::Phase>(i);
    EXPECT_EQ(parsePhase(toName(p)), p);
  }
  EXPECT_EQ(toName(msg::Phase::kStabilized), "STABILIZED");
  EXPECT_EQ(toName(static_cast<msg::Phase>(99)), "UNKNOWN");
  EXPECT_THROW(parsePhase("approach"), IntrospectError);
}

TEST(Json, NonFiniteBecomesNullAndReadsBackAsNaN) {
  msg::MissionStatus s;
  s.target_rate_rad_s = std::numeric_limits<double>::quiet_NaN();
  const std::string text = toJson(s).dump();
  EXPECT_NE(text.find("\"target_rate_rad_s\":null"), std::string::npos) << text;
  EXPECT_TRUE(std::isnan(fromJsonAs<msg::MissionStatus>(json::parse(text)).target_rate_rad_s));
}

// A string that is not UTF-8 (a peer's malformed sample; IDL strings are octets): each invalid
// byte shown as U+FFFD, so dump() never throws; valid UTF-8 (up to 4-byte forms) unchanged.
TEST(Json, InvalidUtf8InAStringIsShownAsReplacementCharacters) {
  msg::MissionStatus s;
  s.reason = std::string("ok \x94 \xC0\xAF end \xED\xA0\x80 \xF0\x9F", 18);
  std::string text;
  ASSERT_NO_THROW(text = toJson(s).dump());
  EXPECT_NE(text.find("\"reason\":\"ok \xEF\xBF\xBD \xEF\xBF\xBD\xEF\xBF\xBD end \xEF\xBF\xBD\xEF\xBF\xBD\xEF\xBF\xBD \xEF\xBF\xBD\xEF\xBF\xBD\""),
            std::string::npos)
      << text;
  s.reason = "\xCE\xA9mega \xE2\x9C\x93 \xF0\x9D\x84\x9E";  // Omega, check mark, G clef
  EXPECT_EQ(toJson(s)["reason"], s.reason);
  EXPECT_EQ(fromJsonAs<msg::MissionStatus>(json::parse(toJson(s).dump())).reason, s.reason);
}

TEST(Json, StrictReaderNamesThePath) {
  json j = toJson(robotState(*std::make_unique<Filler>()));
  auto message = [](const json& bad) {
    try {
      fromJsonAs<msg::RobotState>(bad, "robot_state");
    } catch (const IntrospectError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  json missing = j;
  missing.erase("ee_twist_I");
  EXPECT_EQ(message(missing), "robot_state.ee_twist_I: missing");
  json extra = j;
  extra["header"]["colour"] = "red";
  EXPECT_EQ(message(extra), "robot_state.header.colour: unknown key");
  json shortQ = j;
  shortQ["base_pose_I"]["orientation"] = json::array({1, 0});
  EXPECT_EQ(message(shortQ),
            "robot_state.base_pose_I.orientation: expected an array of 4 numbers, got [1,0]");
  json badType = j;
  badType["q_rad"][2] = "x";
  EXPECT_EQ(message(badType), "robot_state.q_rad.2: expected a number, got \"x\"");
  json negative = j;
  negative["header"]["step"] = -1;
  EXPECT_EQ(message(negative), "robot_state.header.step: expected a non-negative integer, got -1");
  json tooBig = j;
  tooBig["at_limit"][0] = 256;
  EXPECT_EQ(message(tooBig), "robot_state.at_limit.0: expected an integer <= 255, got 256");
  json status = toJson(msg::MissionStatus{});
  status["phase"] = "LUNCH";
  EXPECT_THROW(fromJsonAs<msg::MissionStatus>(status), IntrospectError);
}

// ---- YAML --------------------------------------------------------------------------------

TEST(Yaml, Ros2EchoLayout) {
  const json j = json::parse(R"({"header":{"step":3,"writer_id":"plant"},"q_rad":[0.5,-1.25],
                                 "empty":[],"flag":true})");
  EXPECT_EQ(toYaml(j),
            "header:\n"
            "  step: 3\n"
            "  writer_id: plant\n"
            "q_rad:\n"
            "- 0.5\n"
            "- -1.25\n"
            "empty: []\n"
            "flag: true\n");
}

TEST(Yaml, ParsesBackToTheSameValues) {
  Filler f;
  msg::MissionStatus s{f.header("true"), msg::Phase::kSafe, "a: b # not a comment", 0.1, 1e-300};
  const json j = toJson(s);
  const YAML::Node y = YAML::Load(toYaml(j));
  EXPECT_EQ(y["header"]["writer_id"].as<std::string>(), "true");
  EXPECT_EQ(y["reason"].as<std::string>(), "a: b # not a comment");
  EXPECT_EQ(y["phase"].as<std::string>(), "SAFE");
  EXPECT_EQ(y["target_rate_rad_s"].as<double>(), 0.1);
  EXPECT_EQ(y["base_rate_rad_s"].as<double>(), 1e-300);
  EXPECT_EQ(y["header"]["step"].as<std::uint64_t>(), s.header.step);

  const json r = toJson(robotState(f));
  const YAML::Node yr = YAML::Load(toYaml(r));
  ASSERT_TRUE(yr["q_rad"].IsSequence());
  ASSERT_EQ(yr["q_rad"].size(), 7u);
  for (std::size_t i = 0; i < 7; ++i) EXPECT_EQ(yr["q_rad"][i].as<double>(), r["q_rad"][i].get<double>());
  EXPECT_EQ(yr["ee_pose_I"]["orientation"][3].as<double>(),
            r["ee_pose_I"]["orientation"][3].get<double>());
}

TEST(Yaml, ScalarsQuotesAndNonFinite) {
  EXPECT_EQ(toYaml(json(42)), "42\n");
  EXPECT_EQ(toYaml(json("")), "\"\"\n");
  EXPECT_EQ(toYaml(json("12")), "\"12\"\n");
  EXPECT_EQ(toYaml(json("-x")), "\"-x\"\n");
  EXPECT_EQ(toYaml(json("plant/1")), "plant/1\n");
  EXPECT_EQ(toYaml(json(std::numeric_limits<double>::quiet_NaN())), ".nan\n");
  EXPECT_EQ(toYaml(json(-std::numeric_limits<double>::infinity())), "-.inf\n");
  EXPECT_EQ(toYaml(json::parse("[[1,2],{\"a\":1,\"b\":[3]}]")), "- - 1\n  - 2\n- a: 1\n  b:\n  - 3\n");
  EXPECT_EQ(toYaml(json::parse(R"({"t":[1,2,3]})"), YamlOptions{2}), "t: <array of 3>\n");
}

// ---- --field ------------------------------------------------------------------------------

TEST(Field, SelectsNestedKeysAndIndices) {
  Filler f;
  const msg::RobotState s = robotState(f);
  const json j = toJson(s);
  EXPECT_EQ(FieldPath::parse("q_rad.2").select(j).get<double>(), s.q_rad[2]);
  EXPECT_EQ(FieldPath::parse("base_pose_I.orientation.0").select(j).get<double>(),
            s.base_pose_I.orientation[0]);
  EXPECT_EQ(FieldPath::parse("header.writer_id").select(j), "plant/1");
  EXPECT_EQ(FieldPath::parse("header").select(j), toJson(s.header));
}

std::string fieldError(const char* path, const json& j) {
  try {
    FieldPath::parse(path).select(j);
  } catch (const FieldError& e) {
    return e.what();
  }
  return "no error";
}

TEST(Field, ErrorsAreClear) {
  const json j = toJson(msg::MissionStatus{});
  EXPECT_EQ(fieldError("phse", j),
            "unknown field 'phse' in --field 'phse' (fields at the top level: header, phase, "
            "reason, target_rate_rad_s, base_rate_rad_s)");
  EXPECT_EQ(fieldError("header.stepp", j),
            "unknown field 'stepp' in --field 'header.stepp' (fields of 'header': step, "
            "sim_time_s, writer_id, seq)");
  EXPECT_EQ(fieldError("phase.x", j), "'phase' is a string, it has no field 'x' (--field 'phase.x')");
  msg::RobotState r;
  r.q_rad = {1, 2, 3};
  const json jr = toJson(r);
  EXPECT_EQ(fieldError("q_rad.3", jr), "index 3 out of range for 'q_rad' (size 3) in --field 'q_rad.3'");
  EXPECT_EQ(fieldError("q_rad.first", jr),
            "'q_rad' is an array of 3; 'first' in --field 'q_rad.first' is not an index");
  EXPECT_THROW(FieldPath::parse("a..b"), FieldError);
  EXPECT_THROW(FieldPath::parse(""), FieldError);
}

TEST(Field, ValidateAgainstDefaultSample) {
  const json def = defaultSampleJson(resolveTopic("robot_state"));
  EXPECT_NO_THROW(FieldPath::parse("q_rad.5").validate(def));  // size unknown before data
  EXPECT_NO_THROW(FieldPath::parse("base_pose_I.orientation.3").validate(def));
  EXPECT_THROW(FieldPath::parse("base_pose_I.orientation.4").validate(def), FieldError);
  EXPECT_THROW(FieldPath::parse("qrad").validate(def), FieldError);
}

// ---- topics -------------------------------------------------------------------------------

TEST(Topics, ResolveFullShortAndSlashedNames) {
  EXPECT_EQ(resolveTopic("grapple/robot_state").name, bus::kRobotState.name);
  EXPECT_EQ(resolveTopic("robot_state").name, bus::kRobotState.name);
  EXPECT_EQ(resolveTopic("/grapple/detumble_plan").qos, bus::QosProfile::kPlan);
  EXPECT_EQ(topicTable().size(), 13u);
  EXPECT_EQ(resolveTopic("initial_state").message_type, "grapple::msg::StepState");
  EXPECT_EQ(resolveTopic("initial_state").qos, bus::QosProfile::kPlan);
  EXPECT_EQ(resolveTopic("heartbeat").message_type, "grapple::msg::Heartbeat");
  EXPECT_EQ(resolveTopic("heartbeat").qos, bus::QosProfile::kHeartbeat);
  EXPECT_EQ(resolveTopic("step_state").message_type, "grapple::msg::StepState");
  EXPECT_EQ(resolveTopic("step_state").qos, bus::QosProfile::kState);
  EXPECT_EQ(resolveTopic("contact_trace").message_type, "grapple::msg::ContactTrace");
  EXPECT_EQ(resolveTopic("contact_trace").qos, bus::QosProfile::kTrace);
  try {
    resolveTopic("robot_states");
    FAIL() << "no error";
  } catch (const TopicError& e) {
    const std::string m = e.what();
    EXPECT_EQ(m.find('\n'), std::string::npos);
    EXPECT_NE(m.find("'robot_states'"), std::string::npos);
    for (const TopicEntry& t : topicTable()) EXPECT_NE(m.find(t.name), std::string::npos) << m;
  }
}

TEST(Topics, EveryEntryDispatchesToItsType) {
  for (const TopicEntry& t : topicTable()) {
    const std::string_view dispatched = visitTopic(t, [](const auto& topic) { return topic.name; });
    EXPECT_EQ(dispatched, t.name);
    EXPECT_TRUE(defaultSampleJson(t).contains("header")) << t.name;
  }
}

// ---- hz statistics ------------------------------------------------------------------------

struct Direct {
  double rate, min, max, std;
};
// Straight from the definition over times[first..last]: periods, mean, population std.
Direct direct(const std::vector<double>& t, std::size_t first, std::size_t last) {
  std::vector<double> p;
  for (std::size_t i = first + 1; i <= last; ++i) p.push_back(t[i] - t[i - 1]);
  double mean = 0, mn = 1e300, mx = -1e300;
  for (double x : p) {
    mean += x / static_cast<double>(p.size());
    mn = std::min(mn, x);
    mx = std::max(mx, x);
  }
  double var = 0;
  for (double x : p) var += (x - mean) * (x - mean) / static_cast<double>(p.size());
  return {1.0 / mean, mn, mx, std::sqrt(var)};
}

TEST(Rate, MatchesDirectComputationOverSlidingWindow) {
  // 50 Hz with deterministic jitter, then a slow stretch the window must forget.
  std::vector<double> t;
  double now = 10.0;
  for (int i = 0; i < 300; ++i) {
    now += (i < 200 ? 0.02 : 0.05) + 0.003 * std::sin(1.7 * i);
    t.push_back(now);
  }
  const std::size_t window = 40;
  RateStats stats(window);
  EXPECT_FALSE(stats.report());
  for (std::size_t i = 0; i < t.size(); ++i) {
    stats.add(t[i]);
    if (i == 0) {
      EXPECT_FALSE(stats.report());
      continue;
    }
    const auto r = stats.report();
    ASSERT_TRUE(r);
    const std::size_t first = i >= window ? i - window : 0;
    const Direct d = direct(t, first, i);
    EXPECT_EQ(r->window, i - first);
    EXPECT_NEAR(r->rate_hz, d.rate, 1e-9 * d.rate);
    EXPECT_DOUBLE_EQ(r->min_s, d.min);
    EXPECT_DOUBLE_EQ(r->max_s, d.max);
    EXPECT_NEAR(r->std_s, d.std, 1e-12);
  }
  EXPECT_NEAR(stats.report()->rate_hz, 20.0, 0.5);  // only the 20 Hz stretch is left
}

TEST(Rate, NewCountAndClockJump) {
  RateStats stats(10);
  stats.add(1.0);
  stats.add(1.5);
  EXPECT_EQ(stats.takeNewCount(), 2u);
  EXPECT_EQ(stats.takeNewCount(), 0u);
  stats.add(0.5);  // went back: start over rather than report a negative period
  EXPECT_FALSE(stats.report());
  stats.add(0.75);
  EXPECT_DOUBLE_EQ(stats.report()->rate_hz, 4.0);
}

}  // namespace
}  // namespace grapple::monitor

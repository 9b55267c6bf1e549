// The RAII layer over Cyclone's C API.
#include <catch2/catch.hpp>
#include <chrono>
#include <cstdlib>
#include <optional>
#include <thread>

#include "idl/process.hpp"
#include "idl/topics.hpp"

using namespace swarm::dds;

namespace {
void loopback_only() { setenv("CYCLONEDDS_URI", loopback_config(8).c_str(), 1); }
}  // namespace

TEST_CASE("Negative returns become errors naming the call", "[dds]") {
  REQUIRE(check(5, "dds_anything") == 5);
  REQUIRE_THROWS_WITH(check(DDS_RETCODE_BAD_PARAMETER, "dds_create_thing"),
                      Catch::Contains("dds_create_thing failed: Bad Parameter"));
  try {
    check(DDS_RETCODE_TIMEOUT, "dds_wait");
    FAIL("no error");
  } catch (const Error& e) {
    REQUIRE(e.code() == DDS_RETCODE_TIMEOUT);
  }
}

TEST_CASE("Creating an entity on a bad handle throws; handles move and close once", "[dds]") {
  loopback_only();
  Participant participant(71);
  const dds_entity_t handle = participant.get();
  REQUIRE(handle > 0);
  Participant moved = std::move(participant);
  REQUIRE(participant.get() == 0);
  REQUIRE(moved.get() == handle);
  moved.reset();
  moved.reset();  // closing twice is safe
  REQUIRE(moved.get() == 0);
  REQUIRE_THROWS_WITH(Publisher(moved, Qos()), Catch::Contains("dds_create_publisher failed"));
}

TEST_CASE("A sample written on a partition is taken on it, and only on it", "[dds]") {
  loopback_only();
  Node node(72);
  auto writer = node.writer(node.topics().step_report, "uav/3", step_qos());
  auto same = node.reader(node.topics().step_report, "uav/3", step_qos());
  auto other = node.reader(node.topics().step_report, "uav/4", step_qos());
  WaitSet waitset(node.participant());
  waitset.attach(same);
  wait_for(waitset, [] {}, [&] { return writer.matched() == 1; }, std::chrono::seconds(10), "the match");
  writer.write(swarm_StepReport{2, 17, -1.5, 1, 0, false, false});
  int taken = 0;
  wait_for(
      waitset,
      [&] {
        taken += same.take_each([](const swarm_StepReport& r) {
          CHECK(r.episode == 2);
          CHECK(r.t == 17);
          CHECK(r.reward == -1.5);
        });
      },
      [&] { return taken == 1; }, std::chrono::seconds(10), "the sample");
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  REQUIRE(other.take_each([](const swarm_StepReport&) {}) == 0);
}

TEST_CASE("A writer tells which participants it reaches; a sample names its sender", "[dds]") {
  loopback_only();
  Node sender(77), receiver(77), bystander(77);
  auto writer = sender.writer(sender.topics().step_report, "uav/1", step_qos());
  auto reader = receiver.reader(receiver.topics().step_report, "uav/1", step_qos());
  REQUIRE(sender.participant().key() != receiver.participant().key());
  WaitSet waitset(receiver.participant());
  waitset.attach(reader);
  wait_for(waitset, [] {}, [&] { return writer.reaches(receiver.participant().key()); }, std::chrono::seconds(10),
           "the writer to reach the receiver");
  REQUIRE_FALSE(writer.reaches(bystander.participant().key()));  // it has no reader
  REQUIRE_FALSE(writer.reaches(sender.participant().key()));
  writer.write(swarm_StepReport{0, 1, 0.0, 0, 0, false, false});
  std::optional<ParticipantKey> from;
  wait_for(
      waitset,
      [&] { reader.take_each([&](const swarm_StepReport&, const dds_sample_info_t& info) { from = reader.sender(info); }); },
      [&] { return from.has_value(); }, std::chrono::seconds(10), "the sample");
  REQUIRE(*from == sender.participant().key());
}

TEST_CASE("Waiting past a deadline names what was awaited", "[dds]") {
  loopback_only();
  Participant participant(73);
  WaitSet waitset(participant);
  REQUIRE_THROWS_WITH(wait_for(waitset, [] {}, [] { return false; }, std::chrono::milliseconds(50), "Godot"),
                      Catch::Contains("timed out after 50 ms waiting for Godot"));
}

TEST_CASE("A network of several hosts is checked and named to every process", "[dds][network]") {
  const auto network = swarm::dds::parse_network("eth0", "10.0.0.1,,node2,10.0.0.3");
  CHECK(network.interface == "eth0");
  CHECK(network.peers == std::vector<std::string>{"10.0.0.1", "node2", "10.0.0.3"});
  CHECK_THROWS_WITH(swarm::dds::parse_network("eth0", ""), Catch::Contains("needs --peers"));
  CHECK_THROWS_WITH(swarm::dds::parse_network("eth0\"/><x", "10.0.0.1"), Catch::Contains("--interface"));
  CHECK_THROWS_WITH(swarm::dds::parse_network("eth0", "10.0.0.1,a b"), Catch::Contains("'a b' is not an address"));
  const std::string config = swarm::dds::interface_config("eth0", network.peers, 12);
  CHECK(config.find("<NetworkInterface name=\"eth0\"/>") != std::string::npos);
  CHECK(config.find("<Peer address=\"node2\"/>") != std::string::npos);
  CHECK(config.find("<MaxAutoParticipantIndex>12<") != std::string::npos);
}

TEST_CASE("Wire loss and fast recovery go into the configuration once, and a bad loss is refused", "[dds][loss]") {
  const auto count = [](const std::string& text, const std::string& what) {
    std::size_t n = 0;
    for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
    return n;
  };
  unsetenv("SWARM_DDS_RECOVERY");
  unsetenv("SWARM_DDS_WIRE_LOSS");
  CHECK(swarm::dds::recovery() == swarm::dds::Recovery::kLazy);  // the loopback loses nothing
  setenv("CYCLONEDDS_URI", loopback_config(8).c_str(), 1);
  CHECK(swarm::dds::ensure_local_config(8).find("HeartbeatInterval") == std::string::npos);
  swarm::dds::use_wire_loss("50");
  CHECK(swarm::dds::wire_loss_permille() == 50);
  CHECK(swarm::dds::recovery() == swarm::dds::Recovery::kFast);
  const std::string lossy = swarm::dds::ensure_local_config(8);  // as a child started with it would
  CHECK(count(lossy, "<XmitLossiness>50</XmitLossiness>") == 1);
  CHECK(count(lossy, "<HeartbeatInterval min=\"500us\" minsched=\"500us\">1ms</HeartbeatInterval>") == 1);
  CHECK(count(lossy, "<NackDelay>0ms</NackDelay>") == 1);
  CHECK(lossy.rfind(loopback_config(8), 0) == 0);  // the caller's configuration, then the fragments
  CHECK_THROWS_WITH(swarm::dds::use_wire_loss("5%"), Catch::Contains("an integer in [0, 1000]"));
  CHECK_THROWS_WITH(swarm::dds::use_wire_loss("1001"), Catch::Contains("'1001'"));
  CHECK_THROWS_WITH(swarm::dds::use_wire_loss(""), Catch::Contains("--wire-loss ''"));
  setenv("SWARM_DDS_RECOVERY", "lazy", 1);
  CHECK(swarm::dds::recovery() == swarm::dds::Recovery::kLazy);  // chosen over the loss
  setenv("SWARM_DDS_RECOVERY", "quick", 1);
  CHECK_THROWS_WITH(swarm::dds::recovery(), Catch::Contains("allowed: fast or lazy"));
  unsetenv("SWARM_DDS_RECOVERY");
  unsetenv("SWARM_DDS_WIRE_LOSS");
  loopback_only();
}

TEST_CASE("ROS 2 names fold the partition into the topic's name and rename the types", "[dds][ros2]") {
  using swarm::dds::Naming;
  using swarm::dds::wire_topic_name;
  CHECK(wire_topic_name("swarm_view", "", Naming::kSwarm) == "swarm_view");
  CHECK(wire_topic_name("swarm_sensor", "uav/3", Naming::kSwarm) == "swarm_sensor");
  CHECK(wire_topic_name("swarm_view", "", Naming::kRos2) == "rt/swarm/view");
  CHECK(wire_topic_name("swarm_sensor", "uav/3", Naming::kRos2) == "rt/swarm/uav_3/sensor");
  CHECK(wire_topic_name("swarm_map_delta", "map", Naming::kRos2) == "rt/swarm/map/map_delta");
  CHECK(std::string(swarm::dds::ros2_descriptor(swarm_ViewFrame_desc).m_typename) ==
        "swarm_msgs::msg::dds_::ViewFrame_");
  CHECK(std::string(swarm::dds::ros2_descriptor(swarm_SensorBundle_desc).m_typename) ==
        "swarm_msgs::msg::dds_::SensorBundle_");
  CHECK_THROWS(swarm::dds::ros2_descriptor(swarm_MassMsg_desc));  // not a topic's type
  setenv("SWARM_DDS_NAMING", "ros3", 1);
  CHECK_THROWS_WITH(swarm::dds::naming(), Catch::Contains("allowed: swarm (the default) or ros2"));
  setenv("SWARM_DDS_NAMING", "ros2", 1);
  CHECK(swarm::dds::naming() == Naming::kRos2);
  unsetenv("SWARM_DDS_NAMING");
  CHECK(swarm::dds::naming() == Naming::kSwarm);
}

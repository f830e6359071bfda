// The one-writer rule (one_writer.hpp) as judge() applies it, without a bus: who binds, who is
// refused (and reported once), and how a restarted participant's writer takes over only once
// the killed one has left (issue 14: a controller restarted mid-run).
#include <gtest/gtest.h>

#include <string>

#include "grapple/participant/one_writer.hpp"

namespace {

using grapple::participant::OneWriter;
using grapple::participant::WriterIdentity;

const auto kRole = [] { return WriterIdentity::kRole; };
const auto kOther = [] { return WriterIdentity::kOther; };
const auto kUnknown = [] { return WriterIdentity::kUnknown; };

TEST(OneWriter, StrictBindsTheRolesFirstWriterAndRefusesStrangersForGood) {
  OneWriter w("grapple/actuator_command", "actuator commands", "the plant", "controller", true);
  EXPECT_TRUE(w.judge(1, 1, "controller", kRole).accept);
  EXPECT_TRUE(w.judge(1, 2, "controller", kRole).accept);
  const OneWriter::Verdict unknown = w.judge(2, 2, "controller", kUnknown);
  EXPECT_FALSE(unknown.accept);
  EXPECT_TRUE(unknown.error);
  EXPECT_EQ(unknown.note,
            "refused actuator commands from a writer of grapple/actuator_command that does not announce itself (it "
            "calls itself 'controller'; 2 writers matched): the plant takes them from its run's one controller only");
  const OneWriter::Verdict again = w.judge(2, 1, "controller", kRole);  // still refused, not reported again
  EXPECT_FALSE(again.accept);
  EXPECT_TRUE(again.note.empty());
  const OneWriter::Verdict other = w.judge(3, 2, "x", kOther);
  EXPECT_FALSE(other.accept);
  EXPECT_NE(other.note.find("that is another participant's"), std::string::npos) << other.note;
  EXPECT_EQ(w.refused(), 3u);
}

TEST(OneWriter, StrictRestartedRolesWriterTakesOverOnceTheOldOneHasLeft) {
  OneWriter w("grapple/actuator_command", "actuator commands", "the plant", "controller", true);
  EXPECT_TRUE(w.judge(1, 1, "controller", kRole).accept);
  // The controller killed and restarted: its new writer is matched while the old one is still
  // matched (until the DDS lease runs out): refused, reported once as a warning, not an error.
  const OneWriter::Verdict waiting = w.judge(2, 2, "controller", kRole);
  EXPECT_FALSE(waiting.accept);
  EXPECT_FALSE(waiting.error);
  EXPECT_EQ(waiting.note,
            "actuator commands from a second writer of grapple/actuator_command of the run's controller ('controller', 2 "
            "writers matched): refused until the bound one has left (a restarted controller?)");
  const OneWriter::Verdict still = w.judge(2, 2, "controller", kRole);
  EXPECT_FALSE(still.accept);
  EXPECT_TRUE(still.note.empty());
  // The old one has left: the new one binds, and the old one would now be refused.
  const OneWriter::Verdict bound = w.judge(2, 1, "controller", kRole);
  EXPECT_TRUE(bound.accept);
  EXPECT_EQ(bound.note, "actuator commands now from another writer of grapple/actuator_command ('controller'): the "
                        "previous one has left");
  EXPECT_TRUE(w.judge(2, 1, "controller", kRole).accept);
  EXPECT_EQ(w.refused(), 2u);
}

TEST(OneWriter, LenientBindsTheFirstAndLetsTheRoleDisplaceAStranger) {
  OneWriter w("grapple/step_state", "states", "the controller", "plant", false);
  EXPECT_TRUE(w.judge(7, 1, "tool", kUnknown).accept);  // a user's own tool came first
  const OneWriter::Verdict second = w.judge(8, 2, "tool2", kUnknown);
  EXPECT_FALSE(second.accept);
  EXPECT_NE(second.note.find("that is a second one"), std::string::npos) << second.note;
  const OneWriter::Verdict plant = w.judge(9, 3, "plant", kRole);
  EXPECT_TRUE(plant.accept);
  EXPECT_NE(plant.note.find("the run's plant, not the writer taken before"), std::string::npos) << plant.note;
  EXPECT_FALSE(w.judge(7, 3, "tool", kUnknown).accept);
}

}  // namespace

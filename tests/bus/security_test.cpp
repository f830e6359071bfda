// DDS Security set-up (docs/security.md), in one process: scripts/make-security.sh writes what
// the bus reads and refuses what it must; the bus names a missing file and the identity before
// creating anything, on both vendors; ddsConfig shows the security settings. The secured missions
// and the refused peers are in tests/participants/launch/launch_security_test.cpp.
#include <gtest/gtest.h>
#include <stdlib.h>

#include <filesystem>
#include <map>
#include <memory>
#include <string>

#include "grapple/bus/bus.hpp"
#include "grapple/test_support/run_command.hpp"
#include "grapple/test_support/security_files.hpp"

namespace {

namespace fs = std::filesystem;
namespace bus = grapple::bus;
using grapple::test_support::runCommand;

const std::string kScript = grapple::test_support::SecurityFiles::script();

class Security : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    files_ = std::make_unique<grapple::test_support::SecurityFiles>("grapple_security_test_");
    ASSERT_EQ(files_->error, "");
    root_ = files_->root;
    dir_ = files_->dir;
    out_ = files_->out;
  }
  static void TearDownTestSuite() { files_.reset(); }

  static bus::ParticipantOptions options(bus::Vendor v, const std::string& name, const std::string& dir,
                                         const std::string& identity = "") {
    bus::ParticipantOptions o;
    o.vendor = v;
    o.domain = 230;  // never reached: every case fails before creating anything
    o.name = name;
    o.security = {.dir = dir, .identity = identity};
    return o;
  }
  // The BusError message of Participant::open, or "opened".
  static std::string openError(const bus::ParticipantOptions& o) {
    try {
      bus::Participant::open(o);
    } catch (const bus::BusError& e) {
      return e.what();
    }
    return "opened";
  }

  static std::unique_ptr<grapple::test_support::SecurityFiles> files_;
  static std::string root_, dir_, out_;
};
std::unique_ptr<grapple::test_support::SecurityFiles> Security::files_;
std::string Security::root_, Security::dir_, Security::out_;

TEST_F(Security, ScriptWritesACaSignedIdentityPerParticipantAndSignedPolicies) {
  for (const char* id : {"plant", "controller", "capture-planner", "detumbler", "logger", "launch", "monitor",
                         "replay", "guest"}) {
    for (const char* f : {"cert.pem", "key.pem", "permissions.xml", "permissions.p7s"})
      EXPECT_TRUE(fs::is_regular_file(dir_ + "/" + id + "/" + f)) << id << "/" << f;
    // Signed by the CA, EC P-256, subject as the permissions' grant names it.
    const auto v = runCommand("openssl verify -CAfile " + dir_ + "/ca.pem " + dir_ + "/" + id + "/cert.pem");
    EXPECT_EQ(v.exit_code, 0) << v.out << v.err;
    const auto k = runCommand("openssl x509 -noout -text -in " + dir_ + "/" + id + "/cert.pem");
    EXPECT_NE(k.out.find("prime256v1"), std::string::npos) << id;
    const auto p = runCommand("openssl smime -verify -text -in " + dir_ + "/" + id + "/permissions.p7s -CAfile " +
                              dir_ + "/ca.pem");
    EXPECT_EQ(p.exit_code, 0) << id << ": " << p.err;
    EXPECT_NE(p.out.find(std::string("<subject_name>CN=") + id + ",O=grapple</subject_name>"), std::string::npos);
    EXPECT_NE(p.out.find("<partition>*</partition>"), std::string::npos) << id << ": the run ids";
    // Only the controller (and the replay, which writes back any logged topic) publishes commands.
    const bool commands = p.out.find("<topic>grapple/actuator_command</topic>") != std::string::npos;
    EXPECT_EQ(commands, std::string(id) == "controller") << id;
    std::size_t topics = 0;
    for (std::size_t at = p.out.find("<topic>"); at != std::string::npos; at = p.out.find("<topic>", at + 1)) ++topics;
    // Publish lists: the plant 9 topics, the controller 2, each planner 1, the replay "*" (any
    // logged topic, never a glob of the script's working directory), the others none; each
    // participant of a mission its heartbeat too; plus "*" to subscribe.
    const std::map<std::string, std::size_t> published = {{"plant", 9 + 1}, {"controller", 2 + 1},
                                                          {"capture-planner", 1 + 1}, {"detumbler", 1 + 1},
                                                          {"logger", 0 + 1}, {"replay", 1}};
    const bool beats = p.out.find("<topic>grapple/heartbeat</topic>") != std::string::npos;
    EXPECT_EQ(beats, published.count(id) > 0 && std::string(id) != "replay") << id;
    EXPECT_EQ(topics, (published.count(id) ? published.at(id) : 0) + 1) << id << ":\n" << p.out;
    if (std::string(id) == "replay") {
      const std::size_t first = p.out.find("<topic>*</topic>");
      EXPECT_NE(p.out.find("<topic>*</topic>", first + 1), std::string::npos) << "publish and subscribe '*':\n" << p.out;
    }
  }
  const auto g = runCommand("openssl smime -verify -text -in " + dir_ + "/governance.p7s -CAfile " + dir_ + "/ca.pem");
  ASSERT_EQ(g.exit_code, 0) << g.err;
  EXPECT_NE(g.out.find("<allow_unauthenticated_participants>false<"), std::string::npos);
  EXPECT_NE(g.out.find("<enable_join_access_control>true<"), std::string::npos);
  EXPECT_NE(g.out.find("<data_protection_kind>ENCRYPT<"), std::string::npos);
  EXPECT_NE(g.out.find("<discovery_protection_kind>ENCRYPT<"), std::string::npos);
  EXPECT_NE(out_.find("guest/cert.pem"), std::string::npos) << "it says what it wrote: " << out_;
}

TEST_F(Security, ScriptRefusesToOverwriteAndBadInputByName) {
  auto r = runCommand(kScript + " " + dir_);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("'" + dir_ + "' exists and is not empty: give --force"), std::string::npos) << r.err;
  r = runCommand(kScript + " --protection SECRET " + root_ + "/other");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("--protection 'SECRET': not a protection kind (ENCRYPT, SIGN, NONE)"), std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(root_ + "/other"));
  r = runCommand(kScript + " " + dir_ + "/ca.pem");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("exists and is not a directory"), std::string::npos) << r.err;
  r = runCommand(kScript + " --bogus " + root_ + "/other");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("unknown option '--bogus'"), std::string::npos) << r.err;
  r = runCommand(kScript);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("usage:"), std::string::npos) << r.err;
}

TEST_F(Security, DirectoryProblemsNameTheFile) {
  EXPECT_EQ(bus::securityDirProblem(dir_), "");
  EXPECT_NE(bus::securityDirProblem(root_ + "/none").find(root_ + "/none: no such directory"), std::string::npos);
  fs::create_directories(root_ + "/half");
  fs::copy_file(dir_ + "/ca.pem", root_ + "/half/ca.pem");
  EXPECT_NE(bus::securityDirProblem(root_ + "/half").find(root_ + "/half/governance.p7s: no such file"),
            std::string::npos)
      << bus::securityDirProblem(root_ + "/half");
}

TEST_F(Security, OpenNamesTheIdentityAndTheMissingFileOnBothVendors) {
  fs::create_directories(root_ + "/nokey");
  fs::copy(dir_, root_ + "/nokey", fs::copy_options::recursive | fs::copy_options::overwrite_existing);
  fs::remove(root_ + "/nokey/plant/key.pem");
  for (const bus::Vendor v : {bus::Vendor::kCycloneDds, bus::Vendor::kFastDds}) {
    SCOPED_TRACE(std::string(bus::vendorName(v)));
    EXPECT_NE(openError(options(v, "plant", root_ + "/nokey"))
                  .find("--secure " + root_ + "/nokey: identity 'plant': " + root_ + "/nokey/plant/key.pem: no such file"),
              std::string::npos)
        << openError(options(v, "plant", root_ + "/nokey"));
    EXPECT_NE(openError(options(v, "plant", dir_, "nobody")).find("no identity 'nobody' (no folder " + dir_ + "/nobody"),
              std::string::npos)
        << openError(options(v, "plant", dir_, "nobody"));
    EXPECT_NE(openError(options(v, "plant", dir_, "../sec")).find("identity '../sec': not a name"), std::string::npos);
    EXPECT_NE(openError(options(v, "plant", root_ + "/none")).find("--secure: " + root_ + "/none: no such directory"),
              std::string::npos);
    EXPECT_NE(openError(options(v, "plant", "", "plant")).find("identity 'plant' given without --secure DIR"),
              std::string::npos);
    bus::ParticipantOptions high = options(v, "plant", dir_);
    high.domain = 231;
    EXPECT_NE(openError(high).find("--secure: DDS domain 231: secured participants use domains 0..230"),
              std::string::npos)
        << openError(high);
  }
}

TEST_F(Security, PrintedConfigurationCarriesTheSecuritySettings) {
  unsetenv("CYCLONEDDS_URI");
  unsetenv("FASTRTPS_DEFAULT_PROFILES_FILE");
  const std::string cyc = bus::ddsConfig(options(bus::Vendor::kCycloneDds, "plant", dir_));
  EXPECT_NE(cyc.find("<Security><Authentication><Library path=\"/"), std::string::npos) << cyc;
  EXPECT_NE(cyc.find("libdds_security_auth.so\" initFunction=\"init_authentication\""), std::string::npos) << cyc;
  EXPECT_NE(cyc.find("<IdentityCertificate>file://" + dir_ + "/plant/cert.pem<"), std::string::npos) << cyc;
  EXPECT_NE(cyc.find("<Permissions>file://" + dir_ + "/plant/permissions.p7s<"), std::string::npos) << cyc;
  const std::string fast = bus::ddsConfig(options(bus::Vendor::kFastDds, "monitor", dir_));
  EXPECT_NE(fast.find("<name>dds.sec.auth.plugin</name><value>builtin.PKI-DH</value>"), std::string::npos) << fast;
  EXPECT_NE(fast.find("<name>dds.sec.crypto.plugin</name><value>builtin.AES-GCM-GMAC</value>"), std::string::npos);
  EXPECT_NE(fast.find("<name>dds.sec.auth.builtin.PKI-DH.private_key</name><value>file://" + dir_ + "/monitor/key.pem<"),
            std::string::npos)
      << fast;
  const std::string plain = bus::ddsConfig(options(bus::Vendor::kFastDds, "monitor", ""));
  EXPECT_EQ(plain.find("dds.sec"), std::string::npos) << plain;
}

}  // namespace

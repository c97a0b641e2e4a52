// A user's DDS configuration merged into the project's: the user's elements replace or add,
// the project's others stay, the account names each, and Cyclone takes the result.
#include "common/dds/config_merge.hpp"

#include <gtest/gtest.h>

#include <fstream>

#include "common/dds/dds.hpp"
#include "common/testing/child_process.hpp"
#include "common/testing/test_domain.hpp"

using namespace qs;

namespace {
const char* kTracing =
    "<CycloneDDS><Domain id=\"any\"><Tracing><Verbosity>warning</Verbosity></Tracing>"
    "<Discovery><LeaseDuration>3s</LeaseDuration></Discovery></Domain></CycloneDDS>";
}

TEST(ConfigMerge, UserElementsReplaceOrAddAndTheProjectsOthersStay) {
  const dds::ConfigMerge m = dds::merge_config_xml(dds::loopback_config_xml({}), kTracing);
  ASSERT_EQ(m.error, "");
  EXPECT_NE(m.xml.find("<Verbosity>warning</Verbosity>"), std::string::npos) << m.xml;
  EXPECT_NE(m.xml.find("<LeaseDuration>3s</LeaseDuration>"), std::string::npos) << m.xml;
  EXPECT_EQ(m.xml.find("1000ms"), std::string::npos) << m.xml;
  // the project's interface, peers and message sizes are still there
  EXPECT_NE(m.xml.find("<NetworkInterface name=\"lo\"/>"), std::string::npos) << m.xml;
  EXPECT_NE(m.xml.find("<Peer address=\"127.0.0.1\"/>"), std::string::npos) << m.xml;
  EXPECT_NE(m.xml.find("<MaxMessageSize>65500B</MaxMessageSize>"), std::string::npos) << m.xml;
  EXPECT_EQ(m.account.rfind("replaced Discovery/LeaseDuration; added Tracing; kept "
                            "Discovery/ParticipantIndex, ",
                            0),
            0u)
      << m.account;
  EXPECT_NE(m.account.find("Discovery/Peers"), std::string::npos) << m.account;
  EXPECT_NE(m.account.find(", General"), std::string::npos) << m.account;
}

TEST(ConfigMerge, AListIsReplacedWholeNotMergedEntryByEntry) {
  const dds::ConfigMerge m = dds::merge_config_xml(
      dds::loopback_config_xml({}),
      "<CycloneDDS><Domain><Discovery><Peers><Peer address=\"198.18.0.3\"/>"
      "<Peer address=\"198.18.0.4\"/></Peers></Discovery></Domain></CycloneDDS>");
  ASSERT_EQ(m.error, "");
  EXPECT_EQ(m.xml.find("127.0.0.1"), std::string::npos) << m.xml;
  EXPECT_NE(m.xml.find("198.18.0.4"), std::string::npos) << m.xml;
  EXPECT_NE(m.account.find("replaced Discovery/Peers"), std::string::npos) << m.account;
}

TEST(ConfigMerge, RefusesWhatIsNoConfigurationWithTheFileName) {
  EXPECT_NE(dds::merge_config_xml(dds::loopback_config_xml({}), "<CycloneDDS><Domain>").error, "");
  EXPECT_NE(dds::merge_config_xml(dds::loopback_config_xml({}), "<Other/>")
                .error.find("expected <CycloneDDS><Domain"),
            std::string::npos);
  test_support::TempDir dir;
  std::ofstream(dir.file("bad.xml")) << "<CycloneDDS><Domain>";
  dds::DomainConfig c;
  c.config_file = dir.file("bad.xml");
  try {
    c.validate();
    FAIL() << "an unclosed element passed";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("bad.xml': not valid XML"), std::string::npos) << e.what();
  }
}

// A participant built from a user's file that names only tracing and the lease: Cyclone
// accepts the merged configuration, and the process says first what it merged.
TEST(ConfigMerge, AParticipantRunsOnTheMergedConfiguration) {
  test_support::TempDir dir;
  std::ofstream(dir.file("user.xml")) << kTracing;
  dds::DomainConfig c;
  c.domain_id = test_support::test_domain();
  c.config_file = dir.file("user.xml");
  std::string merged;
  const std::string xml = dds::domain_config_xml(c, &merged);
  EXPECT_EQ(
      merged.rfind("dds: " + dir.file("user.xml") + " merged into the project's settings: ", 0), 0u)
      << merged;
  dds::Participant p(c, "merge-test");
  EXPECT_GT(p.handle(), 0);
}

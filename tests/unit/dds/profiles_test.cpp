// Every profile file of deploy/qos/ loads (one bad element rejects a whole file in Fast DDS)
// and every named profile creates its entity; impaired profiles install the link they declare.
#include "dds/profiles.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "dds/participant.hpp"
#include "dds/reader.hpp"
#include "dds/topics.hpp"
#include "dds/writer.hpp"

namespace mrnav::dds {
namespace {

namespace fs = std::filesystem;

std::uint32_t testDomain() { return 150 + static_cast<std::uint32_t>(::getpid() % 80); }

std::string uniqueTopic(const std::string& name) {
  return "mrnav_test/" + std::to_string(::getpid()) + "/" + name;
}

std::vector<std::string> qosFiles() {
  std::vector<std::string> files;
  for (const auto& e : fs::directory_iterator(MRNAV_QOS_DIR)) {
    if (e.path().extension() == ".xml") {
      files.push_back(e.path().string());
    }
  }
  std::sort(files.begin(), files.end());
  return files;
}

/// This process's scratch directory, removed at exit.
struct ScratchDir {
  fs::path path{fs::temp_directory_path() / ("mrnav_profiles_test_" + std::to_string(::getpid()))};
  ScratchDir() { fs::create_directories(path); }
  ~ScratchDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

/// Writes `content` to a file of the scratch directory and returns its path.
std::string writeTemp(const std::string& name, const std::string& content) {
  static const ScratchDir dir;
  const fs::path p = dir.path / name;
  std::ofstream(p) << content;
  return p.string();
}

ParticipantOptions options(const std::string& name) {
  ParticipantOptions o;
  o.domain_id = testDomain();
  o.name = name;
  return o;
}

TEST(Profiles, DeployDirectoryHasTheDocumentedFiles) {
  const auto files = qosFiles();
  std::vector<std::string> names;
  for (const auto& f : files) {
    names.push_back(fs::path(f).filename().string());
  }
  for (const char* expected : {"qos_classes.xml", "link_clean.xml", "link_lossy.xml",
                               "link_lossy_fast.xml", "link_template.xml"}) {
    EXPECT_NE(std::find(names.begin(), names.end(), expected), names.end()) << expected;
  }
}

TEST(Profiles, EveryFileLoadsAndEveryProfileCreatesItsEntity) {
  const auto loaded = loadProfileDirectory(MRNAV_QOS_DIR);
  ASSERT_EQ(loaded.size(), qosFiles().size());
  std::vector<std::string> writers;
  std::vector<std::string> readers;
  std::vector<std::string> participants;
  for (const auto& f : loaded) {
    const ProfileNames names = listProfiles(f);
    participants.insert(participants.end(), names.participants.begin(), names.participants.end());
    writers.insert(writers.end(), names.data_writers.begin(), names.data_writers.end());
    readers.insert(readers.end(), names.data_readers.begin(), names.data_readers.end());
    // Code creates entities only from participant, data_writer and data_reader profiles; any
    // other kind would go untested here.
    EXPECT_TRUE(names.publishers.empty() && names.subscribers.empty() && names.topics.empty())
        << f << " declares publisher/subscriber/topic profiles: create them in this test too";
  }
  ASSERT_FALSE(participants.empty());
  ASSERT_FALSE(writers.empty());
  ASSERT_EQ(writers.size(), readers.size());
  for (const auto& p : participants) {
    SCOPED_TRACE(p);
    Participant participant(p, options("profiles_test_" + p));
    for (const auto& w : writers) {
      SCOPED_TRACE(w);
      Writer<msgs::Odometry> writer(participant, uniqueTopic(p + "/" + w), w);
      EXPECT_EQ(writer.status().samples, 0u);
    }
    for (const auto& r : readers) {
      SCOPED_TRACE(r);
      Reader<msgs::Odometry> reader(participant, uniqueTopic(p + "/" + r), r);
      EXPECT_EQ(reader.statistics().accepted, 0u);
    }
  }
}

TEST(Profiles, TopicsHeaderNamesExistingProfiles) {
  loadProfileDirectory(MRNAV_QOS_DIR);
  Participant participant(qos::kLinkClean, options("profiles_test_names"));
  for (const char* w : {qos::kStateWriter, qos::kCommandWriter, qos::kSignalWriter,
                        qos::kEventWriter, qos::kTrajectoryWriter, qos::kMapWriter,
                        qos::kProbeWriter}) {
    EXPECT_NO_THROW(Writer<msgs::LinkProbe>(participant, uniqueTopic(w), w)) << w;
  }
  for (const char* r : {qos::kStateReader, qos::kCommandReader, qos::kSignalReader,
                        qos::kEventReader, qos::kTrajectoryReader, qos::kMapReader,
                        qos::kProbeReader}) {
    EXPECT_NO_THROW(Reader<msgs::LinkProbe>(participant, uniqueTopic(r), r)) << r;
  }
  for (const char* p : {qos::kLinkCleanUdp, qos::kLinkLossy, qos::kLinkLossyFast}) {
    EXPECT_NO_THROW(Participant(p, options(std::string("names_") + p))) << p;
  }
}

TEST(Profiles, LinkProfilesDeclareTheirModel) {
  loadProfileDirectory(MRNAV_QOS_DIR);
  const Participant clean(qos::kLinkClean, options("clean"));
  EXPECT_FALSE(clean.impaired());
  const Participant lossy(qos::kLinkLossy, options("lossy"));
  ASSERT_TRUE(lossy.impaired());
  EXPECT_DOUBLE_EQ(lossy.link()->drop_probability, 0.25);
  EXPECT_DOUBLE_EQ(lossy.link()->delay_mean_s, 1.0);
  EXPECT_FALSE(lossy.link()->impair_discovery);
  EXPECT_EQ(lossy.link()->seed, mixSeed(1, 0));
  const Participant fast(qos::kLinkLossyFast, options("fast"));
  ASSERT_TRUE(fast.impaired());
  EXPECT_DOUBLE_EQ(fast.link()->delay_mean_s, 0.02);
}

TEST(Profiles, UnknownProfileNamesAreProfileErrors) {
  loadProfileDirectory(MRNAV_QOS_DIR);
  EXPECT_THROW(Participant("no_such_profile", options("x")), ProfileError);
  const Participant p(qos::kLinkClean, options("unknown_endpoint_profiles"));
  EXPECT_THROW(Writer<msgs::LinkProbe>(p, uniqueTopic("w"), "no_such_writer"), ProfileError);
  EXPECT_THROW(Reader<msgs::LinkProbe>(p, uniqueTopic("r"), "no_such_reader"), ProfileError);
}

TEST(Profiles, OneBadElementRejectsTheWholeFile) {
  const std::string path = writeTemp("bad.xml", R"(<?xml version="1.0" encoding="UTF-8" ?>
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles"><profiles>
  <data_writer profile_name="bad_file_good_writer"><qos><reliability><kind>RELIABLE</kind></reliability></qos></data_writer>
  <data_writer profile_name="bad_file_bad_writer"><qos><reliabilty><kind>RELIABLE</kind></reliabilty></qos></data_writer>
</profiles></dds>)");
  EXPECT_THROW(loadProfileFile(path), ProfileError);
  EXPECT_THROW(loadProfileFile(writeTemp("missing_dir/none.xml", "")), ProfileError);
}

/// A participant profile with `rtps_body` inside <rtps>, plus a UDP transport "tid".
std::string participantFile(const std::string& profile, const std::string& tid,
                            const std::string& rtps_body) {
  return R"(<?xml version="1.0" encoding="UTF-8" ?>
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles"><profiles>
  <transport_descriptors>
    <transport_descriptor><transport_id>)" +
         tid + R"(</transport_id><type>UDPv4</type></transport_descriptor>
    <transport_descriptor><transport_id>)" +
         tid + R"(_shm</transport_id><type>SHM</type></transport_descriptor>
  </transport_descriptors>
  <participant profile_name=")" +
         profile + R"("><rtps>)" + rtps_body + R"(</rtps></participant>
</profiles></dds>)";
}

std::string linkProperty(const std::string& name, const std::string& value) {
  return "<propertiesPolicy><properties><property><name>" + name + "</name><value>" + value +
         "</value></property></properties></propertiesPolicy>";
}

TEST(Profiles, ImpairedProfileThatCouldBypassTheWireIsRefused) {
  const std::string pid = std::to_string(::getpid());
  const std::string builtin = "builtin_" + pid;
  loadProfileFile(writeTemp(
      "builtin.xml",
      participantFile(builtin, "t1_" + pid, linkProperty("mrnav.link.drop_probability", "0.5"))));
  EXPECT_THROW(Participant(builtin, options("builtin")), ProfileError);

  const std::string shm = "shm_" + pid;
  loadProfileFile(writeTemp(
      "shm.xml",
      participantFile(shm, "t2_" + pid,
                      "<userTransports><transport_id>t2_" + pid +
                          "</transport_id><transport_id>t2_" + pid +
                          "_shm</transport_id></userTransports><useBuiltinTransports>false</"
                          "useBuiltinTransports>" +
                          linkProperty("mrnav.link.delay_mean_s", "0.1"))));
  EXPECT_THROW(Participant(shm, options("shm")), ProfileError);

  const std::string typo = "typo_" + pid;
  loadProfileFile(writeTemp(
      "typo.xml", participantFile(typo, "t3_" + pid,
                                  "<userTransports><transport_id>t3_" + pid +
                                      "</transport_id></userTransports>"
                                      "<useBuiltinTransports>false</useBuiltinTransports>" +
                                      linkProperty("mrnav.link.drop_probabilty", "0.1"))));
  try {
    Participant p(typo, options("typo"));
    FAIL() << "expected ProfileError";
  } catch (const ProfileError& e) {
    EXPECT_NE(std::string(e.what()).find("mrnav.link.drop_probabilty"), std::string::npos);
  }

  const std::string ok = "udp_only_" + pid;
  loadProfileFile(
      writeTemp("ok.xml", participantFile(ok, "t4_" + pid,
                                          "<userTransports><transport_id>t4_" + pid +
                                              "</transport_id></userTransports>"
                                              "<useBuiltinTransports>false</useBuiltinTransports>" +
                                              linkProperty("mrnav.link.drop_probability", "0.1"))));
  const Participant p(ok, options("ok"));
  ASSERT_TRUE(p.impaired());
  EXPECT_DOUBLE_EQ(p.link()->drop_probability, 0.1);
}

TEST(Profiles, ListsProfileNamesWithoutLoading) {
  const ProfileNames names = listProfiles(std::string(MRNAV_QOS_DIR) + "/link_clean.xml");
  EXPECT_EQ(names.participants,
            (std::vector<std::string>{"mrnav_link_clean", "mrnav_link_clean_udp"}));
  EXPECT_EQ(names.transports.size(), 3u);
  EXPECT_THROW((void)listProfiles(writeTemp("broken.xml", "<dds><profiles>")), ProfileError);
}

}  // namespace
}  // namespace mrnav::dds

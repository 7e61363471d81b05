#include "dds/profiles.hpp"

#include <tinyxml2.h>

#include <algorithm>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/log/Log.hpp>
#include <filesystem>
#include <memory>
#include <mutex>
#include <set>
#include <vector>

namespace mrnav::dds {
namespace {

namespace flog = eprosima::fastdds::dds;

/// Keeps the XML parser's error messages (what Fast DDS says about the element it refused) so
/// that a rejected file's ProfileError can name the element and the reason. Registered once, in
/// addition to Fast DDS's own console consumer.
class ParserErrors final : public flog::LogConsumer {
 public:
  struct Shared {
    std::mutex mutex;
    std::vector<std::string> messages;
  };
  explicit ParserErrors(std::shared_ptr<Shared> shared) : shared_(std::move(shared)) {}
  void Consume(const flog::Log::Entry& entry) override {
    const std::string category = entry.context.category != nullptr ? entry.context.category : "";
    if (entry.kind == flog::Log::Kind::Error && category == "XMLPARSER") {
      std::lock_guard<std::mutex> lock(shared_->mutex);
      if (shared_->messages.size() < 64) {
        shared_->messages.push_back(entry.message);
      }
    }
  }

 private:
  std::shared_ptr<Shared> shared_;
};

std::shared_ptr<ParserErrors::Shared> parserErrors() {
  static const std::shared_ptr<ParserErrors::Shared> shared = [] {
    auto s = std::make_shared<ParserErrors::Shared>();
    flog::Log::RegisterConsumer(std::make_unique<ParserErrors>(s));
    return s;
  }();
  return shared;
}

/// The distinct parser messages, innermost (first logged) first.
std::string describe(const std::vector<std::string>& messages) {
  std::string out;
  std::set<std::string> seen;
  for (const std::string& m : messages) {
    if (seen.insert(m).second && m.rfind("Error parsing '", 0) != 0) {
      out += (out.empty() ? "" : "; ") + m;
    }
  }
  return out;
}

std::mutex& loadedMutex() {
  static std::mutex m;
  return m;
}

std::set<std::string>& loadedFiles() {
  static std::set<std::string> files;
  return files;
}

void collect(const tinyxml2::XMLElement* profiles, ProfileNames& out) {
  for (const tinyxml2::XMLElement* e = profiles->FirstChildElement(); e != nullptr;
       e = e->NextSiblingElement()) {
    const std::string kind = e->Name();
    if (kind == "transport_descriptors") {
      for (const tinyxml2::XMLElement* t = e->FirstChildElement("transport_descriptor");
           t != nullptr; t = t->NextSiblingElement("transport_descriptor")) {
        const tinyxml2::XMLElement* id = t->FirstChildElement("transport_id");
        if (id != nullptr && id->GetText() != nullptr) {
          out.transports.emplace_back(id->GetText());
        }
      }
      continue;
    }
    const char* name = e->Attribute("profile_name");
    if (name == nullptr) {
      continue;
    }
    if (kind == "participant") {
      out.participants.emplace_back(name);
    } else if (kind == "publisher") {
      out.publishers.emplace_back(name);
    } else if (kind == "subscriber") {
      out.subscribers.emplace_back(name);
    } else if (kind == "topic") {
      out.topics.emplace_back(name);
    } else if (kind == "data_writer") {
      out.data_writers.emplace_back(name);
    } else if (kind == "data_reader") {
      out.data_readers.emplace_back(name);
    }
  }
}

}  // namespace

void loadProfileFile(const std::string& path) {
  std::error_code ec;
  const std::filesystem::path canonical = std::filesystem::weakly_canonical(path, ec);
  const std::string key = ec ? path : canonical.string();
  std::lock_guard<std::mutex> lock(loadedMutex());
  if (loadedFiles().count(key) != 0) {
    return;
  }
  if (!std::filesystem::is_regular_file(key)) {
    throw ProfileError("QoS profile file not found: " + path);
  }
  const auto errors = parserErrors();
  {
    std::lock_guard<std::mutex> errors_lock(errors->mutex);
    errors->messages.clear();
  }
  const auto rc =
      eprosima::fastdds::dds::DomainParticipantFactory::get_instance()->load_XML_profiles_file(key);
  if (rc != eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
    flog::Log::Flush();
    std::string why;
    {
      std::lock_guard<std::mutex> errors_lock(errors->mutex);
      why = describe(errors->messages);
    }
    throw ProfileError("Fast DDS rejected QoS profile file " + path + ": " +
                       (why.empty() ? std::string("not a valid profiles document") : why) +
                       " (one invalid element rejects the whole file)");
  }
  loadedFiles().insert(key);
}

std::vector<std::string> loadProfileDirectory(const std::string& directory) {
  std::vector<std::string> files;
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(directory, ec)) {
    if (entry.is_regular_file() && entry.path().extension() == ".xml") {
      files.push_back(entry.path().string());
    }
  }
  if (ec) {
    throw ProfileError("cannot read QoS profile directory " + directory + ": " + ec.message());
  }
  if (files.empty()) {
    throw ProfileError("no *.xml QoS profile file in " + directory);
  }
  std::sort(files.begin(), files.end());
  for (const auto& f : files) {
    loadProfileFile(f);
  }
  return files;
}

ProfileNames listProfiles(const std::string& path) {
  tinyxml2::XMLDocument doc;
  if (doc.LoadFile(path.c_str()) != tinyxml2::XML_SUCCESS) {
    throw ProfileError("cannot parse XML file " + path + ": " + doc.ErrorStr());
  }
  ProfileNames names;
  const tinyxml2::XMLElement* root = doc.RootElement();
  if (root == nullptr) {
    return names;
  }
  if (std::string(root->Name()) == "profiles") {
    collect(root, names);
    return names;
  }
  for (const tinyxml2::XMLElement* p = root->FirstChildElement("profiles"); p != nullptr;
       p = p->NextSiblingElement("profiles")) {
    collect(p, names);
  }
  return names;
}

}  // namespace mrnav::dds

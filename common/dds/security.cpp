#include "dds/security.hpp"

#include <openssl/err.h>
#include <openssl/pem.h>
#include <openssl/pkcs7.h>
#include <openssl/x509.h>
#include <openssl/x509_vfy.h>
#include <tinyxml2.h>

#include <cstdio>
#include <filesystem>
#include <memory>

#include "dds/profiles.hpp"

namespace mrnav::dds {
namespace {

namespace prop = security_property;
constexpr const char* kRobotPrefix = "robot_";

/// unique_ptr deleter calling an OpenSSL (or C library) free function.
template <auto Free>
struct Deleter {
  template <class T>
  void operator()(T* p) const {
    Free(p);
  }
};
using FileCloser = Deleter<&std::fclose>;
using X509Free = Deleter<&X509_free>;
using KeyFree = Deleter<&EVP_PKEY_free>;
using BioFree = Deleter<&BIO_free>;
using Pkcs7Free = Deleter<&PKCS7_free>;
using StoreFree = Deleter<&X509_STORE_free>;
using StoreCtxFree = Deleter<&X509_STORE_CTX_free>;
struct StackFree {
  void operator()(STACK_OF(X509) * s) const { sk_X509_free(s); }
};
using X509Ptr = std::unique_ptr<X509, X509Free>;

/// Names one file of the identity in an error: path, property key, reason.
[[noreturn]] void fail(const std::string& path, const char* key, const std::string& reason) {
  std::string openssl;
  for (unsigned long e = ERR_get_error(); e != 0; e = ERR_get_error()) {
    char buf[256];
    ERR_error_string_n(e, buf, sizeof(buf));
    openssl = buf;  // keep the innermost
  }
  throw ProfileError("security file '" + path + "' (" + key + "): " + reason +
                     (openssl.empty() ? "" : " [" + openssl + "]"));
}

std::string require(const std::string& dir, const char* name, const char* key) {
  const std::filesystem::path p = std::filesystem::path(dir) / name;
  std::error_code ec;
  if (!std::filesystem::is_regular_file(p, ec)) {
    fail(p.string(), key, "missing (an identity directory of deploy/security/make-team.sh holds it)");
  }
  return std::filesystem::absolute(p, ec).string();
}

X509Ptr readCertificate(const std::string& path, const char* key) {
  std::unique_ptr<std::FILE, FileCloser> f(std::fopen(path.c_str(), "r"));
  if (!f) {
    fail(path, key, "cannot be opened");
  }
  X509Ptr cert(PEM_read_X509(f.get(), nullptr, nullptr, nullptr));
  if (!cert) {
    fail(path, key, "not a PEM X.509 certificate");
  }
  return cert;
}

std::string subjectOf(X509* cert) {
  std::unique_ptr<BIO, BioFree> bio(BIO_new(BIO_s_mem()));
  X509_NAME_print_ex(bio.get(), X509_get_subject_name(cert), 0, XN_FLAG_RFC2253);
  char* data = nullptr;
  const long n = BIO_get_mem_data(bio.get(), &data);
  return std::string(data, static_cast<std::size_t>(n));
}

/// The signed content of an S/MIME document, verified against `ca` as Fast DDS does (the
/// signer certificate is the CA itself; certificates inside the message are ignored).
std::string verifiedContent(const std::string& path, const char* key, X509* ca,
                            const std::string& ca_path) {
  std::unique_ptr<BIO, BioFree> in(BIO_new_file(path.c_str(), "r"));
  if (!in) {
    fail(path, key, "cannot be opened");
  }
  BIO* content = nullptr;
  std::unique_ptr<PKCS7, Pkcs7Free> p7(SMIME_read_PKCS7(in.get(), &content));
  std::unique_ptr<BIO, BioFree> content_owner(content);
  if (!p7) {
    fail(path, key, "not an S/MIME signed document (sign it with openssl smime -sign -text)");
  }
  std::unique_ptr<STACK_OF(X509), StackFree> signers(sk_X509_new_null());
  sk_X509_push(signers.get(), ca);
  std::unique_ptr<BIO, BioFree> out(BIO_new(BIO_s_mem()));
  if (PKCS7_verify(p7.get(), signers.get(), nullptr, content, out.get(),
                   PKCS7_TEXT | PKCS7_NOVERIFY | PKCS7_NOINTERN) != 1) {
    fail(path, key,
         "signature does not verify against the permissions CA '" + ca_path +
             "' (the document was modified after signing, or signed by another CA)");
  }
  char* data = nullptr;
  const long n = BIO_get_mem_data(out.get(), &data);
  return std::string(data, static_cast<std::size_t>(n));
}

tinyxml2::XMLElement* parseDocument(tinyxml2::XMLDocument& doc, const std::string& text,
                                    const std::string& path, const char* key, const char* section) {
  if (doc.Parse(text.c_str(), text.size()) != tinyxml2::XML_SUCCESS) {
    fail(path, key, std::string("signed content is not well-formed XML: ") + doc.ErrorStr());
  }
  tinyxml2::XMLElement* root = doc.FirstChildElement("dds");
  tinyxml2::XMLElement* body = root != nullptr ? root->FirstChildElement(section) : nullptr;
  if (body == nullptr) {
    fail(path, key, std::string("signed content has no <dds><") + section + "> element");
  }
  return body;
}

}  // namespace

std::string robotPartition(RobotId robot) { return kRobotPrefix + std::to_string(robot.value); }

std::vector<std::string> subscriberPartitions() { return {"", std::string(kRobotPrefix) + "*"}; }

bool parseRobotPartition(const std::string& partition, RobotId& robot) {
  const std::string prefix = kRobotPrefix;
  if (partition.size() <= prefix.size() || partition.compare(0, prefix.size(), prefix) != 0 ||
      partition.size() > prefix.size() + 9) {
    return false;
  }
  std::uint32_t value = 0;
  for (std::size_t i = prefix.size(); i < partition.size(); ++i) {
    if (partition[i] < '0' || partition[i] > '9') {
      return false;
    }
    value = value * 10 + static_cast<std::uint32_t>(partition[i] - '0');
  }
  robot = RobotId{value};
  return true;
}

std::vector<std::pair<std::string, std::string>> SecurityIdentity::properties() const {
  const auto uri = [](const std::string& p) { return "file://" + p; };
  return {{prop::kAuthPlugin, "builtin.PKI-DH"},
          {prop::kIdentityCa, uri(identity_ca)},
          {prop::kIdentityCertificate, uri(certificate)},
          {prop::kPrivateKey, uri(private_key)},
          {prop::kAccessPlugin, "builtin.Access-Permissions"},
          {prop::kPermissionsCa, uri(permissions_ca)},
          {prop::kGovernance, uri(governance)},
          {prop::kPermissions, uri(permissions)},
          {prop::kCryptoPlugin, "builtin.AES-GCM-GMAC"}};
}

SecurityIdentity loadSecurityIdentity(const std::string& directory) {
  std::error_code ec;
  if (!std::filesystem::is_directory(directory, ec)) {
    throw ProfileError("security identity directory '" + directory +
                       "' does not exist (create the team with deploy/security/make-team.sh)");
  }
  SecurityIdentity id;
  id.directory = directory;
  id.identity_ca = require(directory, "identity_ca.pem", prop::kIdentityCa);
  id.certificate = require(directory, "cert.pem", prop::kIdentityCertificate);
  id.private_key = require(directory, "key.pem", prop::kPrivateKey);
  id.permissions_ca = require(directory, "permissions_ca.pem", prop::kPermissionsCa);
  id.governance = require(directory, "governance.p7s", prop::kGovernance);
  id.permissions = require(directory, "permissions.p7s", prop::kPermissions);
  ERR_clear_error();

  const X509Ptr identity_ca = readCertificate(id.identity_ca, prop::kIdentityCa);
  const X509Ptr cert = readCertificate(id.certificate, prop::kIdentityCertificate);
  {
    std::unique_ptr<X509_STORE, StoreFree> store(X509_STORE_new());
    X509_STORE_add_cert(store.get(), identity_ca.get());
    std::unique_ptr<X509_STORE_CTX, StoreCtxFree> ctx(X509_STORE_CTX_new());
    X509_STORE_CTX_init(ctx.get(), store.get(), cert.get(), nullptr);
    if (X509_verify_cert(ctx.get()) != 1) {
      const int err = X509_STORE_CTX_get_error(ctx.get());
      fail(id.certificate, prop::kIdentityCertificate,
           std::string("not accepted by the identity CA '") + id.identity_ca +
               "': " + X509_verify_cert_error_string(err));
    }
  }
  {
    std::unique_ptr<std::FILE, FileCloser> f(std::fopen(id.private_key.c_str(), "r"));
    std::unique_ptr<EVP_PKEY, KeyFree> key(
        f ? PEM_read_PrivateKey(f.get(), nullptr, nullptr, nullptr) : nullptr);
    if (!key) {
      fail(id.private_key, prop::kPrivateKey, "not a readable, unencrypted PEM private key");
    }
    if (X509_check_private_key(cert.get(), key.get()) != 1) {
      fail(id.private_key, prop::kPrivateKey,
           "does not belong to the certificate '" + id.certificate + "'");
    }
  }
  id.subject = subjectOf(cert.get());

  const X509Ptr permissions_ca = readCertificate(id.permissions_ca, prop::kPermissionsCa);
  {
    const std::string text =
        verifiedContent(id.governance, prop::kGovernance, permissions_ca.get(), id.permissions_ca);
    tinyxml2::XMLDocument doc;
    tinyxml2::XMLElement* rules =
        parseDocument(doc, text, id.governance, prop::kGovernance, "domain_access_rules");
    if (rules->FirstChildElement("domain_rule") == nullptr) {
      fail(id.governance, prop::kGovernance, "signed content has no <domain_rule>");
    }
  }
  {
    const std::string text = verifiedContent(id.permissions, prop::kPermissions,
                                             permissions_ca.get(), id.permissions_ca);
    tinyxml2::XMLDocument doc;
    tinyxml2::XMLElement* permissions =
        parseDocument(doc, text, id.permissions, prop::kPermissions, "permissions");
    bool granted = false;
    for (auto* grant = permissions->FirstChildElement("grant"); grant != nullptr;
         grant = grant->NextSiblingElement("grant")) {
      const auto* subject = grant->FirstChildElement("subject_name");
      granted = granted || (subject != nullptr && subject->GetText() != nullptr &&
                            id.subject == subject->GetText());
    }
    if (!granted) {
      fail(id.permissions, prop::kPermissions,
           "no <grant> for the certificate's subject '" + id.subject + "'");
    }
  }
  return id;
}

}  // namespace mrnav::dds

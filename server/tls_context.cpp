#include "server/tls_context.h"

#include "core/input_error.h"
#include "core/input_file.h"

#include <openssl/err.h>
#include <openssl/ssl.h>

namespace tessera::server {
namespace {

/// OpenSSL's reason for the last failure, for the message.
std::string openssl_reason() {
  const unsigned long e = ERR_get_error();
  ERR_clear_error();
  if (e == 0) return "unknown error";
  char buf[256];
  ERR_error_string_n(e, buf, sizeof buf);
  return buf;
}

}  // namespace

TlsContext::TlsContext(const std::string& cert_file, const std::string& key_file) {
  ctx_ = SSL_CTX_new(TLS_server_method());
  if (!ctx_) throw std::runtime_error("cannot create a TLS context: " + openssl_reason());
  SSL_CTX_set_min_proto_version(ctx_, TLS1_2_VERSION);
  // Answers are written in pieces as sockets take them.
  SSL_CTX_set_mode(ctx_, SSL_MODE_ENABLE_PARTIAL_WRITE | SSL_MODE_ACCEPT_MOVING_WRITE_BUFFER);
  try {
    // Regular files of sane size: OpenSSL would block on a FIFO.
    check_input_file(cert_file, cert_file, "certificate file", 1 << 20);
    check_input_file(key_file, key_file, "key file", 1 << 20);
    if (SSL_CTX_use_certificate_chain_file(ctx_, cert_file.c_str()) != 1)
      throw InputError(InputError::Kind::Invalid, cert_file, "not a PEM certificate chain (" + openssl_reason() + ")");
    if (SSL_CTX_use_PrivateKey_file(ctx_, key_file.c_str(), SSL_FILETYPE_PEM) != 1)
      throw InputError(InputError::Kind::Invalid, key_file, "not a PEM private key (" + openssl_reason() + ")");
    if (SSL_CTX_check_private_key(ctx_) != 1)
      throw InputError(InputError::Kind::Invalid, key_file, "the key is not the one of the certificate " + cert_file);
  } catch (...) {
    SSL_CTX_free(ctx_);
    throw;
  }
}

TlsContext::~TlsContext() { SSL_CTX_free(ctx_); }

}  // namespace tessera::server

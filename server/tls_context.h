#pragma once
/// The server's TLS certificate and key (`tessera serve --tls-cert FILE
/// --tls-key FILE`, PEM), loaded once into an OpenSSL context that every
/// connection's session is made from. TLS 1.2 at least.
#include <memory>
#include <string>

struct ssl_ctx_st;

namespace tessera::server {

class TlsContext {
 public:
  /// Throws InputError naming the file when the certificate chain or the key
  /// cannot be read, or the key is not the certificate's.
  TlsContext(const std::string& cert_file, const std::string& key_file);
  ~TlsContext();
  TlsContext(const TlsContext&) = delete;
  TlsContext& operator=(const TlsContext&) = delete;

  [[nodiscard]] ssl_ctx_st* get() const { return ctx_; }

 private:
  ssl_ctx_st* ctx_ = nullptr;
};

}  // namespace tessera::server

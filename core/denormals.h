#pragma once
/// Flush-to-zero and denormals-are-zero for the current thread while a scope
/// runs: denormal arithmetic takes a microcode slow path (tens of cycles per
/// operation) and never matters for radiance. The previous mode is restored
/// afterwards, since render threads belong to TBB's pool.
#include <xmmintrin.h>

namespace tessera {

class DenormalsOff {
 public:
  DenormalsOff() : saved_(_mm_getcsr()) { _mm_setcsr(saved_ | 0x8040); }
  ~DenormalsOff() { _mm_setcsr(saved_); }
  DenormalsOff(const DenormalsOff&) = delete;
  DenormalsOff& operator=(const DenormalsOff&) = delete;

 private:
  unsigned saved_;
};

}  // namespace tessera

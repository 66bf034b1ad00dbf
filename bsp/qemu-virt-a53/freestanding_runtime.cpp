// The C functions the compiler may call on its own (struct copies, zeroing, comparisons), for an
// image linked without a C library (aarch64-none.cmake). Byte loops: the image runs with the MMU
// off, where an unaligned word access faults, and these are off the tick's hot path (the tick
// copies small structs, which the compiler inlines).
#include <cstddef>

extern "C" {

void* memcpy(void* destination, const void* source, std::size_t length) {
  auto* to = static_cast<unsigned char*>(destination);
  const auto* from = static_cast<const unsigned char*>(source);
  while (length--) *to++ = *from++;
  return destination;
}

void* memmove(void* destination, const void* source, std::size_t length) {
  auto* to = static_cast<unsigned char*>(destination);
  const auto* from = static_cast<const unsigned char*>(source);
  if (to < from) {
    while (length--) *to++ = *from++;
  } else {
    to += length;
    from += length;
    while (length--) *--to = *--from;
  }
  return destination;
}

void* memset(void* destination, int value, std::size_t length) {
  auto* to = static_cast<unsigned char*>(destination);
  while (length--) *to++ = static_cast<unsigned char>(value);
  return destination;
}

int memcmp(const void* left, const void* right, std::size_t length) {
  const auto* a = static_cast<const unsigned char*>(left);
  const auto* b = static_cast<const unsigned char*>(right);
  for (; length--; ++a, ++b)
    if (*a != *b) return *a < *b ? -1 : 1;
  return 0;
}

std::size_t strlen(const char* text) {
  std::size_t length = 0;
  while (text[length]) ++length;
  return length;
}

// A pure virtual call cannot happen in this image (no abstract object is ever called through);
// the symbol is needed by classes with pure virtual functions (CoefficientStore).
void __cxa_pure_virtual() {
  for (;;) {
  }
}

// Static objects with destructors register them; the image never exits through them.
int __cxa_atexit(void (*)(void*), void*, void*) { return 0; }
void* __dso_handle = nullptr;

}  // extern "C"

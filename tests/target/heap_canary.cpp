// Deliberately uses the heap (malloc and the global operator new): the negative test of
// tools/check-no-heap.py, which must fail on this image and name both and this file.
#include <cstdlib>

extern "C" int sftc_image_main() {
  void* volatile p = std::malloc(16);
  std::free(p);
  int* volatile q = new int(1);
  delete q;
  return 0;
}

// operator new's failure path (std::__throw_bad_alloc -> abort) needs these newlib syscalls; a
// real image never links them, the canary must link so that the check can read it.
extern "C" void _exit(int /*status*/) {
  for (;;) {
  }
}
extern "C" int _kill(int /*pid*/, int /*sig*/) {
  return -1;
}
extern "C" int _getpid() {
  return 1;
}

// spheremesh-edit: interactive sphere-mesh tweaking (being written).
#include <cstdio>
int main() {
  std::puts("spheremesh-edit: not ready");
  return 1;
}

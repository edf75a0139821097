// The kernel's count of CAN frames received on every interface (/proc/net/can/stats), read
// before and after a run: what the kernel filters dropped is that count minus what the
// node's socket saw. -1 where the file is missing (no CAN core, or another kernel).
#pragma once

#include <cstdio>
#include <cstring>

namespace fc::app::linux_node {

inline long long read_proc_can_received_frames() {
  std::FILE* f = std::fopen("/proc/net/can/stats", "r");
  if (f == nullptr) return -1;
  long long rx = -1;
  char line[256];
  while (std::fgets(line, sizeof line, f) != nullptr) {
    long long v = 0;
    if (std::sscanf(line, " %lld received frames", &v) == 1 && std::strstr(line, "received frames (") != nullptr) {
      rx = v;
      break;
    }
  }
  std::fclose(f);
  return rx;
}

}  // namespace fc::app::linux_node

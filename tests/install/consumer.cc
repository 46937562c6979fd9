// Links the installed libcsrbfcodec: writes a container and reads it back.
#include <csrbf/container.h>
#include <csrbf/header.h>

#include <cstdio>

int main() {
  csrbf::Header h;
  h.point_count = 1;
  h.center_count = 2;
  h.sigma = 1;
  h.delta = 0.5;
  csrbf::Bytes file;
  csrbf::ContainerWriter w(csrbf::AppendTo(&file));
  if (!w.WriteHeader(h).ok()) return 1;
  csrbf::ContainerReader r;
  r.Push(file);
  auto e = r.Next();
  if (!e.ok() || *e != csrbf::ContainerEvent::kHeader) return 1;
  std::printf("installed libcsrbfcodec read a header with N=%u\n", r.header().point_count);
  return r.header().point_count == 1 ? 0 : 1;
}

// LoadPointCloud: the tools' input with normals estimated where the file has
// none (ReadPly, encoder side), for csrbf-enc and the benchmarks.
#include <string>

#include "csrbf/ply.h"
#include "tools/common/ply_input.h"

namespace csrbf::tools {

Result<InputCloud> LoadPointCloud(const std::string& spec) {
  const PlyReaders estimating{&ReadPlyFile, &ReadPlyStream};
  CSRBF_ASSIGN_OR_RETURN(InputCloud c, LoadPointCloudWith(spec, estimating));
  if (c.normals.size() != c.positions.size())
    return Status(ErrorCode::kInvalidArgument, spec + ": no normals could be found or estimated");
  return c;
}

}  // namespace csrbf::tools

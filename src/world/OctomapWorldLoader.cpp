// loadOctomapWorld(): an OctoMap binary tree (.bt) into the height field (HeightFieldBuilder holds the
// algorithm). Occupied leaves become voxel boxes: a finest leaf is a point at its centre, a coarse (pruned)
// leaf covers its whole footprint and height.

#include <octomap/OcTree.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

#include "hitmap/common/Error.h"
#include "hitmap/world/HeightFieldBuilder.h"
#include "hitmap/world/WorldLoader.h"

namespace hitmap::world {

namespace {

const char* const kBinaryHeader = "# Octomap OcTree binary file";
constexpr int kTreeDepth = 16;  // fixed in OctoMap 1.9

struct BtHeader {
  std::string id;
  long long size = -1;  // nodes, as the header states
  double res = 0.0;
  std::size_t data_offset = 0;
};

// The header as OctoMap reads it (AbstractOcTree::readHeader): keyword lines up to "data".
BtHeader parseHeader(const std::string& path, const std::string& bytes) {
  BtHeader h;
  std::size_t pos = 0;
  int line_no = 0;
  bool found_data = false;
  while (pos < bytes.size()) {
    const std::size_t eol = bytes.find('\n', pos);
    if (eol == std::string::npos) break;
    std::string line = bytes.substr(pos, eol - pos);
    pos = eol + 1;
    ++line_no;
    if (line_no == 1) continue;  // the magic line, checked by the caller
    std::istringstream words(line);
    std::string key;
    if (!(words >> key) || key[0] == '#') continue;
    if (key == "data") {
      found_data = true;
      break;
    }
    bool ok = true;
    if (key == "id") {
      ok = static_cast<bool>(words >> h.id);
    } else if (key == "size") {
      ok = static_cast<bool>(words >> h.size) && h.size >= 0;
    } else if (key == "res") {
      ok = static_cast<bool>(words >> h.res) && h.res > 0.0 && std::isfinite(h.res);
    }  // OctoMap skips other keywords; so do we
    if (!ok) throw Error(fileError(path, line_no, "bad value in OctoMap header line '" + line + "'"));
  }
  if (!found_data) throw Error(fileError(path, "truncated OctoMap file: header has no 'data' line"));
  if (h.id.empty()) throw Error(fileError(path, "OctoMap header has no 'id' line"));
  if (h.size < 0) throw Error(fileError(path, "OctoMap header has no 'size' line"));
  if (!(h.res > 0.0)) throw Error(fileError(path, "OctoMap header has no 'res' line"));
  h.data_offset = pos;
  return h;
}

// Walks the node stream exactly as OccupancyOcTreeBase::readBinaryNode() will: two bytes per inner node,
// two bits per child (01 free leaf, 10 occupied leaf, 11 inner node, 00 none). OctoMap itself neither checks
// for the end of the data nor for the depth, so a truncated or corrupt tree is refused here first.
// Returns the node count (root included), as OcTree::size() will report it.
std::size_t countNodes(const std::string& path, const std::string& bytes, std::size_t offset) {
  std::size_t nodes = 1;  // the root
  std::size_t pos = offset;
  // Depth-first, as readBinaryNode recurses: `pending` holds the depths of inner nodes still to read. Siblings
  // share a depth, so popping them in any order consumes the bytes in the file's order.
  std::vector<int> pending{0};
  while (!pending.empty()) {
    const int depth = pending.back();
    pending.pop_back();
    if (pos + 2 > bytes.size())
      throw Error(fileError(path, "truncated OctoMap file: node data ends at byte " + std::to_string(bytes.size()) +
                                      " (" + std::to_string(nodes) + " nodes read)"));
    const auto lo = static_cast<unsigned char>(bytes[pos]);
    const auto hi = static_cast<unsigned char>(bytes[pos + 1]);
    pos += 2;
    int inner_children = 0;
    for (int i = 0; i < 8; ++i) {
      const unsigned bits = ((i < 4 ? lo : hi) >> (2 * (i % 4))) & 3u;
      if (bits == 0) continue;
      if (depth >= kTreeDepth)
        throw Error(fileError(path, "corrupt OctoMap data: a node below the maximum depth " +
                                        std::to_string(kTreeDepth) + " at byte " + std::to_string(pos - 2)));
      ++nodes;
      if (bits == 3) ++inner_children;
    }
    for (int k = 0; k < inner_children; ++k) pending.push_back(depth + 1);
  }
  return nodes;
}

}  // namespace

World loadOctomapWorld(const std::string& path, const Options& options) {
  const HeightFieldBuilder::Params params = HeightFieldBuilder::paramsFromOptions(options, path, 1);

  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw Error(fileError(path, "cannot open OctoMap: no such file"));
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(fileError(path, "cannot open OctoMap file"));
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::string first = bytes.substr(0, bytes.find('\n'));
  if (!first.empty() && first.back() == '\r') first.pop_back();
  if (first.compare(0, std::string(kBinaryHeader).size(), kBinaryHeader) != 0)
    throw Error(fileError(path, 1, "not an OctoMap binary tree: the first line must be '" + std::string(kBinaryHeader) +
                                       "' (an .ot file needs converting to .bt)"));

  const BtHeader header = parseHeader(path, bytes);
  // OctoMap's readBinary() skips the node data of an empty tree; readBinaryData() below does not, and on data it
  // cannot parse (at the end of the file it keeps re-reading stale bits) it recursed until the stack overflowed
  // (fuzzing found it, with "size 0.08" read as 0). An empty tree has no voxels: refuse it here.
  if (header.size == 0) throw Error(fileError(path, "OctoMap tree is empty (header says size 0)"));
  {
    const std::size_t nodes = countNodes(path, bytes, header.data_offset);
    if (nodes != static_cast<std::size_t>(header.size))
      throw Error(fileError(path, "corrupt OctoMap data: header says " + std::to_string(header.size) +
                                      " nodes, the data holds " + std::to_string(nodes)));
  }

  octomap::OcTree tree(header.res);
  // The header is checked above; reading only the node data skips readBinary()'s unconditional
  // "Reading binary octree type" line on stderr (Debian builds OctoMap with debug output).
  in.clear();
  in.seekg(static_cast<std::streamoff>(header.data_offset));
  if (!tree.readBinaryData(in) || tree.size() != static_cast<std::size_t>(header.size))
    throw Error(fileError(path, "OctoMap cannot read the tree"));

  HeightFieldBuilder builder(params);
  const double res = tree.getResolution();
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    if (!tree.isNodeOccupied(*it)) continue;
    const double half = 0.5 * it.getSize();
    const octomap::point3d c = it.getCoordinate();
    const Vec3 centre(c.x(), c.y(), c.z());
    builder.addBox(centre - Vec3::Constant(half), centre + Vec3::Constant(half), res);
  }
  if (builder.empty()) throw Error(fileError(path, "OctoMap tree has no occupied voxels"));
  return builder.build(std::filesystem::path(path).stem().string(), path);
}

}  // namespace hitmap::world

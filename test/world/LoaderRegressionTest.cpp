// Inputs the fuzz targets (fuzz/, scripts/fuzz.sh) found, minimised: each must be refused with a hitmap::Error
// naming the file, and before the loader allocates what the few bytes ask for. The files that are fine next to
// them still load, so the checks do not refuse good input.
#include <gtest/gtest.h>

#include <string>

#include "hitmap/common/Error.h"
#include "hitmap/world/WorldLoader.h"
#include "support/Expect.h"

namespace hitmap::world {
namespace {

class LoaderRegressionTest : public ::testing::Test {
 protected:
  std::string write(const std::string& name, const std::string& text) const { return scratch_.write(name, text); }
  // What loading the PCD file `path` with its default options throws.
  std::string pcdError(const std::string& path) const {
    return test::errorOf([&] { loadPcdWorld(path, Options(path)); });
  }
  // 2 x 2 points on the floor, 1 m apart: at resolution 1, four ground cells at z = 0.
  std::string floorCloud(const std::string& name) const {
    return write(name,
                 "VERSION .7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 2\nHEIGHT 2\n"
                 "POINTS 4\nDATA ascii\n0.5 0.5 0\n1.5 0.5 0\n0.5 1.5 0\n1.5 1.5 0\n");
  }
  test::ScratchDir scratch_;
};

using test::errorOf;

// A header asking for 20000 x 20000 cells (3.2 GB of world) in 45 bytes: refused for the missing rows before
// the world is allocated (the fuzzer saw malloc(1600000000)).
TEST_F(LoaderRegressionTest, MovingAiHugeHeaderWithoutRowsIsRefusedBeforeAllocating) {
  const std::string path = write("huge.map", "type octile\nheight 20000\nwidth 20000\nmap\n");
  const std::string what = errorOf([&] { loadMovingAiWorld(path, Options(path)); });
  EXPECT_EQ(what, path + ":5: file ends after 0 of the 20000 map rows");
}

TEST_F(LoaderRegressionTest, MovingAiShortRowIsRefusedWithItsLine) {
  const std::string path = write("short.map", "type octile\nheight 2\nwidth 3\nmap\n...\n..\n");
  const std::string what = errorOf([&] { loadMovingAiWorld(path, Options(path)); });
  EXPECT_EQ(what, path + ":6: map row 1 has 2 cells, the header says width 3");
  const std::string good = write("good.map", "type octile\nheight 2\nwidth 3\nmap\n..@\nT..\n");
  const World w = loadMovingAiWorld(good, Options(good));
  EXPECT_EQ(w.sizeX(), 3);
  EXPECT_EQ(w.sizeY(), 2);
  EXPECT_TRUE(w.isBlocked(2, 1));  // '@' in the first (north) row
  EXPECT_TRUE(w.isBlocked(0, 0));  // 'T'
  EXPECT_FALSE(w.isBlocked(1, 0));
}

// PCL's readHeader() resizes its buffer to WIDTH x HEIGHT x point size: 200 million points of 12 bytes (2.4 GB)
// from 120 bytes. Refused before PCL sees the file.
TEST_F(LoaderRegressionTest, PcdAsciiHeaderPromisingMorePointsThanTheBodyIsRefused) {
  const std::string path = write("huge_ascii.pcd",
                                 "VERSION .7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 200000000\n"
                                 "HEIGHT 1\nPOINTS 200000000\nDATA ascii\n1 2 3\n");
  const std::string what = errorOf([&] { loadPcdWorld(path, Options(path)); });
  EXPECT_EQ(what, path +
                      ": header promises 200000000 points of 12 bytes, more than the 6 bytes of ascii data after "
                      "the header can hold");
}

TEST_F(LoaderRegressionTest, PcdBinaryAndCompressedHeadersPromisingTooMuchAreRefused) {
  const std::string header =
      "VERSION .7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 100000\nHEIGHT 1000\n"
      "POINTS 100000000\n";
  const std::string binary = write("huge_binary.pcd", header + "DATA binary\n" + std::string(24, '\0'));
  EXPECT_EQ(errorOf([&] { loadPcdWorld(binary, Options(binary)); }),
            binary +
                ": truncated binary PCD: header promises 100000000 points (1200000112 bytes) but the file has "
                "136 bytes");
  const std::string packed = write("huge_packed.pcd", header + "DATA binary_compressed\n" + std::string(16, '\0'));
  EXPECT_EQ(errorOf([&] { loadPcdWorld(packed, Options(packed)); }),
            packed +
                ": header promises 100000000 points of 12 bytes, more than the 16 bytes of binary_compressed "
                "data after the header can hold");
}

// COUNT 1333...3 (94 digits; fuzz/findings/pcd-crash-2ba5...): PCL reads it with istream >> int as INT_MAX and
// allocated 154 GB for 36 points. Header numbers that are no plain whole number, or beyond PCL's range, are refused.
TEST_F(LoaderRegressionTest, PcdHeaderNumbersPclWouldMisreadAreRefused) {
  auto pcd = [&](const std::string& name, const std::string& count, const std::string& width) {
    return write(name, "VERSION .7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT " + count + "\nWIDTH " + width +
                           "\nHEIGHT 1\nPOINTS 2\nDATA ascii\n0 0 0\n0 0.3 0\n");
  };
  const std::string huge = pcd("huge_count.pcd", "1 " + std::string(94, '3') + " 1", "2");
  EXPECT_EQ(pcdError(huge), huge + ": header line COUNT: '333333333333333333333...' is not a whole number");
  const std::string big = pcd("big_count.pcd", "1 33554432 1", "2");
  EXPECT_EQ(pcdError(big), big + ": header line COUNT: 33554432 is more than 16777216");
  const std::string negative = pcd("negative_width.pcd", "1 1 1", "-2");
  EXPECT_EQ(pcdError(negative), negative + ": header line WIDTH: '-2' is not a whole number");
  const std::string wide = pcd("wide.pcd", "1 1 1", "4294967298");
  EXPECT_EQ(pcdError(wide), wide + ": header line WIDTH: 4294967298 is more than 2147483647");
}

// "SIZEUNT 1 1 1" and no TYPE line (fuzz/findings/pcd-crash-62ac...): PCL takes the line for SIZE (it matches the
// start of the word), then copies each 1-byte x, y, z 4 bytes wide into PointXYZ, past the end of its buffer
// (AddressSanitizer: heap-buffer-overflow in pcl::fromPCLPointCloud2).
TEST_F(LoaderRegressionTest, PcdFieldsWithoutFloatSizeAndTypeAreRefused) {
  // What loading a file of `header` and two points says, after its path ("FILE: ...").
  auto refusal = [&](const std::string& name, const std::string& header) {
    const std::string path = write(name, header + "WIDTH 2\nHEIGHT 1\nPOINTS 2\nDATA ascii\n0 0 0\n0 0.3 0\n");
    const std::string what = pcdError(path);
    return what.rfind(path, 0) == 0 ? what.substr(path.size()) : what;
  };
  EXPECT_EQ(refusal("no_type.pcd", "VERSION .7\nFIELDS x y z\nSIZEUNT 1 1 1\n"),
            ": not a readable PCD file (3 FIELDS but 0 TYPE values)");
  EXPECT_EQ(refusal("byte_xyz.pcd", "VERSION .7\nFIELDS x y z\nSIZE 1 1 1\nTYPE F F F\n"),
            ": field x must be a float (TYPE F, SIZE 4, COUNT 1), got TYPE F, SIZE 1, COUNT 1");
  EXPECT_EQ(refusal("double_z.pcd", "VERSION .7\nFIELDS x y z\nSIZE 4 4 8\nTYPE F F F\n"),
            ": field z must be a float (TYPE F, SIZE 4, COUNT 1), got TYPE F, SIZE 8, COUNT 1");
  // A DATA line does not end PCL's header (fuzz/findings/pcd-crash-7aff...: fields defined after a first DATA line):
  // the lines after it count as PCL counts them.
  EXPECT_EQ(refusal("late_fields.pcd", "VERSION .7\nDATA ascii\nFIELDS x y z\nSIZE 1 1 1\nTYPE F F F\n"),
            ": field x must be a float (TYPE F, SIZE 4, COUNT 1), got TYPE F, SIZE 1, COUNT 1");
  // Other fields may be anything PCL reads: an 8-bit intensity next to float x, y, z loads.
  const std::string mixed = write("mixed.pcd",
                                  "VERSION .7\nFIELDS x y z i\nSIZE 4 4 4 1\nTYPE F F F U\nCOUNT 1 1 1 1\n"
                                  "WIDTH 2\nHEIGHT 1\nPOINTS 2\nDATA ascii\n0.5 0.5 0 7\n1.5 0.5 0 9\n");
  Options options(mixed);
  options.set("resolution", "1");
  EXPECT_EQ(loadPcdWorld(mixed, options).sizeX(), 2);
}

// Fields redefined after POINTS (fuzz/findings/pcd-crash-a60a...: a second header glued into the first):
// readHeader() sizes the buffer at the POINTS line from the 12-byte points then declared, pcl::fromPCLPointCloud2
// then reads points of the 16 bytes declared later, past the buffer's end.
TEST_F(LoaderRegressionTest, PcdWhoseFieldsGrowAfterItsPointsLineIsRefused) {
  const std::string path = write("late_growth.pcd",
                                 "VERSION .7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 2\nHEIGHT 1\n"
                                 "POINTS 2\nFIELDS x y z i\nSIZE 4 4 4 4\nTYPE F F F F\nCOUNT 1 1 1 1\nDATA ascii\n"
                                 "0 0 0 1\n0 0.3 0 1\n");
  EXPECT_EQ(pcdError(path),
            path + ": not a readable PCD file (WIDTH x HEIGHT = 2 points, but POINTS makes room for 1)");
}

TEST_F(LoaderRegressionTest, PcdThatHoldsWhatItPromisesStillLoads) {
  const std::string path = floorCloud("fine.pcd");
  Options options(path);
  options.set("resolution", "1");
  const World w = loadPcdWorld(path, options);
  int ground = 0;
  for (int iy = 0; iy < w.sizeY(); ++iy)
    for (int ix = 0; ix < w.sizeX(); ++ix)
      if (!w.isVoid(ix, iy)) {
        ++ground;
        EXPECT_FLOAT_EQ(w.ground(ix, iy), 0.0f);
      }
  EXPECT_EQ(ground, 4);
}

// 200 points, one of them 808 km from the rest (fuzz/findings/pcd-timeout-*): a grid of 1.3e8 cells (1 GB) filled
// for 6 s. The extent is refused before the world is allocated, naming max_cells.
TEST_F(LoaderRegressionTest, PcdWithAStrayFarPointIsRefusedByItsExtent) {
  const std::string path = write("stray.pcd",
                                 "VERSION .7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 3\nHEIGHT 1\n"
                                 "POINTS 3\nDATA ascii\n0.5 0.5 0\n1.5 0.5 0\n0.5 30000000 0\n");
  Options options(path);
  options.set("resolution", "1");
  EXPECT_EQ(errorOf([&] { loadPcdWorld(path, options); }),
            path +
                ": the data spans 2 x 30000000 m: 60000000 cells of 1 m, more than max_cells (50000000); a stray "
                "point far from the rest? Use a coarser resolution or ?max_cells=N");
  // The limit is an option: four cells are too many for max_cells=3, and a bad value is refused by name.
  const std::string fine = floorCloud("fine4.pcd");
  Options small(fine);
  small.set("resolution", "1");
  EXPECT_EQ(loadPcdWorld(fine, small).sizeX(), 2);
  small.set("max_cells", "3");
  EXPECT_NE(errorOf([&] { loadPcdWorld(fine, small); }).find("4 cells of 1 m, more than max_cells (3)"),
            std::string::npos);
  small.set("max_cells", "0");
  EXPECT_EQ(errorOf([&] { loadPcdWorld(fine, small); }),
            fine + ": option 'max_cells' must be a number of cells >= 1, got 0");
}

// A 77-byte PNG whose header says 30000 x 30000 RGBA at 16 bit: OpenCV allocated 7.2 GB for it before decoding.
TEST_F(LoaderRegressionTest, MapServerPngLargerThanThePixelLimitIsRefusedBeforeDecoding) {
  std::string png("\x89PNG\r\n\x1a\n\0\0\0\x0dIHDR\0\0\x75\x30\0\0\x75\x30\x10\x06\0\0\0", 29);
  png += std::string(4, '\0') + std::string("\0\0\0\0IEND", 8) + std::string(4, '\0');  // CRCs are not checked first
  const std::string image = write("huge.png", png);
  const std::string yaml = write("huge.yaml",
                                 "image: huge.png\nresolution: 0.05\norigin: [0, 0, 0]\nnegate: 0\n"
                                 "occupied_thresh: 0.65\nfree_thresh: 0.196\n");
  EXPECT_EQ(errorOf([&] { loadMapServerWorld(yaml, Options(yaml)); }),
            image + ": PNG of 30000 x 30000 pixels is too large (image of " + yaml + ")");
}

// 14 bytes, "P2 55 2555255 5" (fuzz/findings/mapserver_pgm-oom-...): an ascii PGM of 140 million samples reserved
// 1.1 GB before reading any (libFuzzer's malloc limit). Refused as truncated, reserving only what the file can hold.
TEST_F(LoaderRegressionTest, AsciiPgmClaimingMoreSamplesThanItsBytesIsRefusedAsTruncated) {
  const std::string image = write("tall.pgm", "P255\n2555255\n5");
  const std::string yaml = write("tall.yaml",
                                 "image: tall.pgm\nresolution: 0.05\norigin: [0, 0, 0]\nnegate: 0\n"
                                 "occupied_thresh: 0.65\nfree_thresh: 0.196\n");
  EXPECT_EQ(errorOf([&] { loadMapServerWorld(yaml, Options(yaml)); }),
            image + ": truncated PGM: header says 55 x 2555255 (140539025 samples), the file holds 0 (image of " +
                yaml + ")");
}

// The fuzzer's input, minimised: "size 0.08" reads as size 0, so the node check was skipped and OctoMap's reader
// recursed over the bytes after "data" until the stack overflowed.
TEST_F(LoaderRegressionTest, OctomapHeaderOfSizeZeroIsRefusedBeforeReadingNodes) {
  const std::string path =
      write("empty.bt", std::string("# Octomap OcTree binary file\nid OcTree\nsize 0.08\nres 0.08\n"
                                    "data\n\xff\xff\xa0\xa0\x00\xfc",
                                    69));
  EXPECT_EQ(errorOf([&] { loadOctomapWorld(path, Options(path)); }),
            path + ": OctoMap tree is empty (header says size 0)");
}

}  // namespace
}  // namespace hitmap::world

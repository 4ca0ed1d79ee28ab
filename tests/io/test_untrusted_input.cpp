// Inputs that once broke a reader (found by fuzzing, tests/fuzz/, or reported): each is rejected with one
// printable line naming the file, where a crash, undefined behaviour or a raw binary echo was before.
#include "creepkit/io/checkpoint.hpp"
#include "creepkit/io/packing_file.hpp"
#include "creepkit/io/trajectory_reader.hpp"
#include "io_test_util.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

namespace ck = creepkit;
using ck::test::temp_path;
using testing::HasSubstr;

namespace {

const std::string kCorpus = std::string(CREEPKIT_TEST_DATA_DIR) + "/../fuzz/corpus/";

/// The error of opening `path` and reading every frame, checked to be one printable line; "" if none.
std::string error_of(const std::filesystem::path& path) {
  try {
    auto r = ck::io::open_trajectory(path);
    for (std::int64_t k = 0; k < r->n_frames(); ++k) r->read_frame(k);
  } catch (const std::runtime_error& e) {
    const std::string m = e.what();
    for (char c : m) EXPECT_TRUE(c >= 0x20 && c <= 0x7e) << "printable: " << m;
    return m;
  }
  return "";
}

/// The error of `read(path)`, checked to be one printable line; a test failure if the file is read.
template <class Read>
std::string read_error(Read read, const std::string& path) {
  try {
    read(path);
  } catch (const std::runtime_error& e) {
    const std::string m = e.what();
    for (char c : m) EXPECT_TRUE(c >= 0x20 && c <= 0x7e) << "printable: " << m;
    return m;
  }
  ADD_FAILURE() << path << " was read";
  return "";
}

std::filesystem::path write_text(const std::string& name, const std::string& text) {
  const auto p = temp_path(name);
  std::ofstream(p, std::ios::binary) << text;
  return p;
}

std::string frame(long step, const std::string& cols, const std::vector<std::string>& atoms) {
  std::ostringstream s;
  s << "ITEM: TIMESTEP\n" << step << "\nITEM: NUMBER OF ATOMS\n" << atoms.size()
    << "\nITEM: BOX BOUNDS pp pp pp\n0 10\n0 10\n0 10\nITEM: ATOMS " << cols << "\n";
  for (const auto& a : atoms) s << a << "\n";
  return s.str();
}

}  // namespace

TEST(UntrustedLammps, HugeWrappedCoordinateIsRejectedBeforeTheImageCast) {
  // Wrapped positions without image counters are unwrapped by minimum image; -1e308 gave an image shift
  // of ~1e307 box lengths, which was converted to int (undefined behaviour).
  const std::vector<std::string> a = {"1 1 2 3", "2 4 5 6"}, b = {"1 -1e308 2 3", "2 4 5 6"};
  const auto p = write_text("huge.dump", frame(0, "id x y z", a) + frame(5, "id x y z", b));
  const std::string m = error_of(p);
  EXPECT_THAT(m, HasSubstr(p.string() + ": line 21: frame 1, grain id 1 moved"));
  EXPECT_THAT(m, HasSubstr("lattice vectors since the previous stored frame"));
}

TEST(UntrustedLammps, ScaledCoordinateOverflowingToInfinityIsRejected) {
  const auto p = write_text("overflow.dump", frame(0, "id xs ys zs", {"1 1e308 0.5 0.5"}));
  EXPECT_THAT(error_of(p), HasSubstr(p.string() + ": line 10: position overflows to a non-finite value"));
}

TEST(UntrustedLammps, BinaryLineIsQuotedCutAndEscaped) {
  std::string text = "ITEM: TIMESTEP\n\x01\x02zz\rq\x0b";
  text.append(300, '\x7f');
  text += '\n';
  const auto p = write_text("binary.dump", text);
  const std::string m = error_of(p);
  EXPECT_THAT(m, HasSubstr(p.string() + ": line 2: TIMESTEP '\\x01\\x02zz\\rq\\x0b\\x7f"));
  EXPECT_THAT(m, HasSubstr("...' is not an integer"));
  EXPECT_LT(m.size(), p.string().size() + 400);
}

TEST(UntrustedPacking, CorruptParametersLinkIsAnErrorNotACrash) {
  // A real packing with one byte of a /parameters link message changed: libhdf5 1.10 crashed in free()
  // under H5G__dense_iterate when the group was listed in name order.
  const std::string p = kCorpus + "packing/regression_parameters_corrupt_link.h5";
  const std::string m = read_error([](const std::string& f) { ck::io::read_packing(f); }, p);
  EXPECT_THAT(m, HasSubstr(p + ": /parameters"));
}

TEST(UntrustedPacking, CorruptGlobalHeapObjectOfAStringIsAnErrorNotAnOutOfBoundsCopy) {
  // A packing whose /parameters strings point into a corrupt global heap collection: libhdf5 1.10 copied
  // the object size the collection claims (H5HG_read), out of bounds.
  const std::string p = kCorpus + "packing/regression_global_heap_object_size.h5";
  const std::string m = read_error([](const std::string& f) { ck::io::read_packing(f); }, p);
  EXPECT_THAT(m, HasSubstr(p + ": /parameters/"));
  EXPECT_THAT(m, HasSubstr("corrupt global heap object"));
}

TEST(UntrustedCheckpoint, CorruptGlobalHeapObjectOfTheOptionsIsAnError) {
  const std::string p = kCorpus + "checkpoint/regression_global_heap_object_size.ckpt";
  const std::string m = read_error([](const std::string& f) { ck::io::read_checkpoint(f); }, p);
  EXPECT_THAT(m, HasSubstr(p + ": "));
  EXPECT_THAT(m, HasSubstr("corrupt global heap object"));
}

TEST(UntrustedTrajectory, ObjectHeaderClaimingAnImpossibleSizeIsAnErrorNamingTheFile) {
  // An H5MD trajectory with one byte of an object header's chunk size changed: libhdf5 1.10 asks malloc for
  // the claimed ~4e16 bytes while it looks a link up (H5Lexists -> H5O_protect), before checking it against
  // the file. glibc refuses and HDF5 reports the failure: the reader must turn it into one line.
  const std::string p = kCorpus + "h5md_trajectory/regression_object_header_size_huge.h5";
  const std::string m = error_of(p);
  EXPECT_THAT(m, HasSubstr(p + ": /"));
}

TEST(UntrustedTrajectory, ChunkTheIndexCannotLookUpIsAnErrorNotA4GbAllocation) {
  // An H5MD trajectory whose chunk index is corrupt (a wrong B-tree signature): the chunk lookup fails, and
  // libhdf5's own read took the chunk's record as storing 2^32 - 1 bytes and allocated them.
  const std::string p = kCorpus + "h5md_trajectory/regression_chunk_index_unreadable.h5";
  const std::string m = error_of(p);
  EXPECT_THAT(m, HasSubstr(p + ": /particles/"));
}

TEST(UntrustedPacking, IntactPackingStillReads) {
  const ck::io::Packing pk = ck::io::read_packing(kCorpus + "packing/oct_n64_p1e-3_s3.h5");
  EXPECT_EQ(pk.state.size(), 64u);
  EXPECT_EQ(pk.parameters.at("shape").at("name"), "octahedron");
}

TEST(UntrustedPacking, CorruptStringLengthIsAnErrorNotA2GbAllocation) {
  // A /parameters string whose stored length says 2^31 bytes: libhdf5 1.10 allocated that much before
  // copying the (small) heap object.
  const std::string p = kCorpus + "packing/regression_string_length_2gb.h5";
  const std::string m = read_error([](const std::string& f) { ck::io::read_packing(f); }, p);
  EXPECT_THAT(m, HasSubstr(p + ": /parameters/"));
  EXPECT_THAT(m, HasSubstr("corrupt global heap object"));
}

TEST(UntrustedPacking, ChunkClaimingMoreThanTheFileIsAnErrorNotA4GbAllocation) {
  // A packing whose chunk index says one chunk of position/step or time stores 4 GB: libhdf5 1.10 allocated the
  // claimed size before reading it.
  const std::string p = kCorpus + "packing/regression_chunk_4gb.h5";
  const std::string m = read_error([](const std::string& f) { ck::io::read_packing(f); }, p);
  EXPECT_THAT(m, HasSubstr(p + ": /particles/grains/position/"));
  EXPECT_THAT(m, HasSubstr(": cannot read"));
}

TEST(UntrustedTrajectory, UnfilteredChunkStoringFewerBytesThanItHoldsIsAnErrorNotAHeapOverflow) {
  // The chunk index says a chunk of position/value (48 bytes, unfiltered) stores 45: libhdf5 1.10 allocated
  // the stored size and copied the chunk's 48 bytes into it.
  for (const char* name : {"regression_chunk_read_heap_overflow_1.h5md", "regression_chunk_read_heap_overflow_2.h5md"}) {
    const std::string p = kCorpus + "h5md_trajectory/" + name;
    EXPECT_THAT(error_of(p), HasSubstr(p + ": /particles/")) << name;
  }
}

TEST(UntrustedTrajectory, ChunkRecordOutsideTheFileIsAnErrorNotA4GbAllocation) {
  // A chunk record of box/edges/value claiming 2^32 - 57 344 bytes at an address inside the file: its end
  // lies outside, and libhdf5 1.10 allocated the claimed size before reading it.
  for (const char* name : {"regression_chunk_read_4gb_1.h5md", "regression_chunk_read_4gb_2.h5md"}) {
    const std::string p = kCorpus + "h5md_trajectory/" + name;
    EXPECT_THAT(error_of(p), HasSubstr(p + ": ")) << name;
  }
}

TEST(UntrustedTrajectory, LocalHeapClaimingMoreThanTheFileIsAnErrorBeforeANameLookup) {
  // The root group's local heap (an old-style group's link names) claims a data segment of 2^64 - 1
  // bytes: libhdf5 1.10 copied a negative size inside H5Lexists.
  const std::string p = kCorpus + "h5md_trajectory/regression_local_heap_negative_size.h5md";
  const std::string m = error_of(p);
  EXPECT_THAT(m, HasSubstr(p + ": /: its local heap"));
}

TEST(UntrustedTrajectory, AttributeWhoseDataspaceOverrunsItsMessageIsAnErrorNotAUseAfterFree) {
  // The box group's "dimension" attribute message (56 bytes) claims a dataspace of 248: libhdf5 1.10
  // decoded past the message into freed memory inside H5Aexists.
  for (const char* name : {"regression_attribute_dataspace_overrun_1.h5md", "regression_attribute_dataspace_overrun_2.h5md"}) {
    const std::string p = kCorpus + "h5md_trajectory/" + name;
    const std::string m = error_of(p);
    EXPECT_THAT(m, HasSubstr(p + ": /particles/trajectory/box: corrupt object header: an attribute message")) << name;
  }
}

TEST(UntrustedTrajectory, ChunkPlacedOverTheSuperblockIsAnErrorNotAHeapOverflow) {
  // The chunk index places a chunk of box/edges/value at address 0, over the superblock: libhdf5 1.10 read
  // 16 bytes past an 8-byte buffer.
  const std::string p = kCorpus + "h5md_trajectory/regression_chunk_over_superblock.h5md";
  EXPECT_THAT(error_of(p), HasSubstr(p + ": /particles/"));
}

TEST(UntrustedCheckpoint, EmptyStringPointingAtA4GbHeapObjectIsAnErrorNotA4GbCopy) {
  // /options is a string of length 0 whose element still refers to a global heap object claiming
  // 2^32 - 137 bytes: libhdf5 1.10 read the object and copied its claimed size.
  const std::string p = kCorpus + "checkpoint/regression_empty_string_4gb_object.ckpt";
  const std::string m = read_error([](const std::string& f) { ck::io::read_checkpoint(f); }, p);
  EXPECT_THAT(m, HasSubstr(p + ": /options"));
  EXPECT_THAT(m, HasSubstr("corrupt global heap object"));
}

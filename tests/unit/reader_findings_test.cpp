// What the fuzz targets of tests/fuzz found in the readers, each fed again as
// found (tests/fuzz/regressions/) or in its smallest form: a named
// aom::Error, or the file read as it should be; never undefined behaviour.
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include <gtest/gtest.h>

#include <aom/errors.hpp>
#include <aom/state.hpp>

#include "aom/core/config_tree.hpp"
#include "aom/evaluation/metrics.hpp"
#include "aom/pipeline/checkpoint.hpp"
#include "aom/recording/recording.hpp"
#include "aom/scene/frame_sources.hpp"
#include "aom/sweep/sweep_file.hpp"
#include "object_model.hpp"
#include "ply_file.hpp"
#include "state_codec.hpp"

namespace {
namespace fs = std::filesystem;

const fs::path kFindings = fs::path(AOM_SOURCE_DIR) / "tests" / "fuzz" / "regressions";

std::string bytesOf(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

fs::path written(const std::string& name, const std::string& bytes) {
  const fs::path file = fs::temp_directory_path() / ("aom_reader_findings_" + name);
  std::ofstream(file, std::ios::binary | std::ios::trunc) << bytes;
  return file;
}

template <class F>
std::string errorOf(F&& f) {
  try {
    f();
  } catch (const aom::Error& e) {
    return e.what();
  }
  return "";
}

// fuzz_checkpoint: the pipeline state's "a loop is in progress" flag was a byte of 63, loaded as a
// bool (UBSan). The reads are Pipeline::restoreCheckpoint's, up to that flag.
TEST(ReaderFindings, ACheckpointBoolOtherThan0Or1IsDamageNotATruthValue) {
  const std::string found = bytesOf(kFindings / "checkpoint_bool_63.bin").substr(1);  // byte 0: the target's mode
  aom::StateReader in(found, "the pipeline");
  Eigen::Matrix4d pose;
  in.read<int>(), in.get(pose), in.read<bool>(), in.read<bool>(), in.read<std::string>(), in.read<double>();
  in.get(pose);
  EXPECT_EQ(in.read<std::uint64_t>(), 0u);  // loops
  EXPECT_EQ(in.read<std::uint64_t>(), 0u);  // edges
  in.read<int>(), in.read<int>();
  EXPECT_NE(errorOf([&] { in.read<bool>(); }).find("the saved state of the pipeline is damaged"), std::string::npos);

  aom::StateWriter out;
  out.put(true), out.put(false);
  const std::string good = out.take();
  aom::StateReader back(good, "flags");
  EXPECT_TRUE(back.read<bool>());
  EXPECT_FALSE(back.read<bool>());
}

// fuzz_checkpoint: a candidate's SupportTask is stored as its 3 bytes; a side past -Z indexed past toString's names.
TEST(ReaderFindings, ACheckpointSupportTaskWithAnUnknownSideIsDamage) {
  aom::planning::CandidateEvaluation candidate;
  aom::StateWriter out;
  aom::pipeline::codec::put(out, candidate);
  for (const auto& [at, value] : {std::pair{0, 6}, {1, 200}, {2, 2}}) {  // approach, support, tip
    std::string bytes = out.bytes();
    bytes[std::size_t(at)] = char(value);
    aom::StateReader in(bytes, "a candidate");
    aom::planning::CandidateEvaluation read;
    EXPECT_NE(errorOf([&] { aom::pipeline::codec::get(in, read); }).find("is damaged"), std::string::npos) << at;
  }
  const std::string bytes = out.bytes();
  aom::StateReader in(bytes, "a candidate");
  aom::planning::CandidateEvaluation read;
  aom::pipeline::codec::get(in, read);
  EXPECT_EQ(read.factors.task, candidate.factors.task);
}

// fuzz_ply_cloud: a face's corner as a float of -8.6e8 was cast to uint32 (UBSan) in the report's readPly.
TEST(ReaderFindings, AReportPlyFaceIndexThatIsNotAWholeNumberIsRefusedByName) {
  const fs::path found = kFindings / "ply_cloud_float_index.ply";
  EXPECT_NE(errorOf([&] { aom::report::readPly(found); }).find("in the PLY data is"), std::string::npos);
}

// fuzz_ply_cloud: blue without red wrote into colours never allocated (null reference) in the report's readPly.
TEST(ReaderFindings, AReportPlyWithBlueButNoRedKeepsItsColours) {
  const aom::report::PlyContent ply = aom::report::readPly(kFindings / "ply_cloud_blue_without_red.ply");
  ASSERT_EQ(ply.xyz.size(), 2u);
  ASSERT_EQ(ply.rgb.size(), 2u);
  EXPECT_EQ(ply.rgb[0][0], 0);  // no red written: 0
}

TEST(ReaderFindings, AReportPlyAnnouncingMoreRowsThanItHoldsIsRefusedBeforeAllocating) {
  const fs::path file = written("huge.ply", "ply\nformat binary_little_endian 1.0\nelement vertex 1000000000000\n"
                                            "property float x\nend_header\n1234");
  EXPECT_NE(errorOf([&] { aom::report::readPly(file); }).find("announces 1000000000000 vertex rows"), std::string::npos);
  fs::remove(file);
}

// Found reading the same files: float colours outside 0-255 were cast to uint8 directly.
TEST(ReaderFindings, APlyCloudClampsFloatColoursAndSkipsEmptyElements) {
  std::string bytes = "ply\nformat binary_little_endian 1.0\nelement nothing 1000000000000000000\n"
                      "element vertex 1\nproperty float x\nproperty float y\nproperty float z\n"
                      "property float red\nproperty float green\nproperty float blue\nend_header\n";
  const float values[] = {1, 2, 3, 300.0f, -5.0f, 17.0f};
  bytes.append(reinterpret_cast<const char*>(values), sizeof values);
  const fs::path file = written("colours.ply", bytes);
  const aom::PointCloud cloud = aom::evaluation::readPlyCloud(file.string());
  ASSERT_EQ(cloud.rgb.size(), 1u);
  EXPECT_EQ(cloud.rgb[0].r, 255);
  EXPECT_EQ(cloud.rgb[0].g, 0);
  EXPECT_EQ(cloud.rgb[0].b, 17);
  fs::remove(file);
}

// fuzz_ply_cloud: `element face -2` read as 2^64 - 2 faces; resizing for them threw std::length_error in readMeshPly.
TEST(ReaderFindings, ARecordingMeshAnnouncingMoreFacesThanItHoldsIsRefusedByName) {
  const fs::path found = kFindings / "ply_cloud_huge_mesh_count.ply";
  EXPECT_NE(errorOf([&] { aom::recording::readMeshPly(found.string()); }).find("ends early: its header announces 8 vertices and"),
            std::string::npos);
}

// fuzz_pcd: PCL's PCDReader dereferenced null on a file with an unknown header line ("FIEL# ...")
// and a second VERSION, which the first header check let through.
TEST(ReaderFindings, APcdHeaderOutOfTheFormatsOrderIsRefusedByName) {
  const fs::path found = kFindings / "pcd_two_headers.pcd";
  EXPECT_NE(errorOf([&] { aom::scene::readOrganisedPcd(found.string()); }).find("is not a PCD header entry"), std::string::npos);
}

// fuzz_pcd: SIZE 2 for a TYPE F field made PCL's readHeader throw std::out_of_range, which escaped as no aom::Error.
TEST(ReaderFindings, APcdFloatFieldOfSize2IsRefusedByName) {
  const fs::path found = kFindings / "pcd_float_of_size_2.pcd";
  EXPECT_NE(errorOf([&] { aom::scene::readOrganisedPcd(found.string()); }).find("a TYPE F of SIZE 2 (4 or 8)"), std::string::npos);
}

// fuzz_pcd: FIELDS x [ z rgb, with binary data starting with "FIELDS", crashed PCL's PCDReader::read
// (PCL reads the data's first line as a header entry: the next test); the name is refused first.
TEST(ReaderFindings, APcdFieldNameThatIsNotANameIsRefusedByName) {
  const fs::path found = kFindings / "pcd_field_named_bracket.pcd";
  EXPECT_NE(errorOf([&] { aom::scene::readOrganisedPcd(found.string()); }).find("the field name '[' is not a name"), std::string::npos);
}

// fuzz_pcd: binary data starting with "COLUMNS" was read by PCL as a second header entry, and crashed it.
TEST(ReaderFindings, APcdWhoseDataStartsLikeAHeaderEntryIsRefusedByName) {
  const fs::path found = kFindings / "pcd_data_starting_with_columns.pcd";
  EXPECT_NE(errorOf([&] { aom::scene::readOrganisedPcd(found.string()); }).find("its data starts with 'COLUMNS'"), std::string::npos);
}

// fuzz_config: `extends:` naming a file whose name is too long for the file system threw
// std::filesystem::filesystem_error out of the loader instead of a problem.
TEST(ReaderFindings, AnExtendsNameTooLongForTheFileSystemIsAProblem) {
  const fs::path file = written("long_extends.yaml", "extends: " + std::string(300, 'a') + ".yaml\n");
  aom::core::Problems problems;
  aom::core::loadConfigFile(file.string(), problems);
  ASSERT_FALSE(problems.empty());
  EXPECT_NE(problems.items().front().message.find("cannot read '"), std::string::npos);
  EXPECT_NE(problems.items().front().message.find("File name too long"), std::string::npos);
  fs::remove(file);
}

// fuzz_mesh_ply: `element face 13333333333333333333300` was converted to size_t from 1.3e22 (UBSan).
TEST(ReaderFindings, ASimMeshPlyCountBeyondTheFileIsRefusedByName) {
  const fs::path found = kFindings / "mesh_ply_count_1e22.ply";
  const fs::path copy = written("count.ply", bytesOf(found));
  std::string message;
  try {
    aom::sim::loadMeshObject(copy.string());
  } catch (const aom::ConfigError& e) {
    message = e.what();
  }
  EXPECT_NE(message.find("is more than the file's"), std::string::npos) << message;
  fs::remove(copy);
}

// fuzz_mesh_ply: a face's vertex index of 1.1e68 was converted to long for the message (UBSan).
TEST(ReaderFindings, ASimMeshPlyFaceIndexBeyondEveryIntegerIsNamedAsGiven) {
  const fs::path copy = written("index.ply", bytesOf(kFindings / "mesh_ply_face_index_1e68.ply"));
  std::string message;
  try {
    aom::sim::loadMeshObject(copy.string());
  } catch (const aom::Error& e) {
    message = e.what();
  }
  EXPECT_NE(message.find("uses vertex index 1.111111111111111"), std::string::npos) << message;
  EXPECT_NE(message.find("e+68, out of range: the file has 8 vertices"), std::string::npos) << message;
  fs::remove(copy);
}

// fuzz_mesh_obj: a map_Kd name longer than the file system allows made
// fs::is_regular_file throw filesystem_error out of the reader.
TEST(ReaderFindings, AnObjTextureNameTooLongForTheFileSystemIsRefusedByName) {
  const std::string input = bytesOf(kFindings / "mesh_obj_map_kd_name_too_long.obj");
  const std::size_t cut = input.find("\n#--mtl--\n");
  ASSERT_NE(cut, std::string::npos);
  const fs::path folder = fs::temp_directory_path() / "aom_reader_findings_long_map_kd";
  fs::create_directories(folder);
  std::ofstream(folder / "textured.obj", std::ios::binary) << input.substr(0, cut);
  std::ofstream(folder / "textured.mtl", std::ios::binary) << input.substr(cut + 10);
  std::string message;
  try {
    aom::sim::loadMeshObject((folder / "textured.obj").string());
  } catch (const aom::Error& e) {
    message = e.what();
  }
  EXPECT_NE(message.find("named by map_Kd at"), std::string::npos) << message;
  EXPECT_NE(message.find("File name too long"), std::string::npos) << message;
  fs::remove_all(folder);
}

// The same for an mtllib name (found reading the fix above, not by the fuzzer).
TEST(ReaderFindings, AnObjMaterialLibraryNameTooLongForTheFileSystemIsRefusedByName) {
  const fs::path copy = written("long_mtllib.obj", bytesOf(kFindings / "mesh_obj_mtllib_name_too_long.obj"));
  std::string message;
  try {
    aom::sim::loadMeshObject(copy.string());
  } catch (const aom::Error& e) {
    message = e.what();
  }
  EXPECT_NE(message.find("material library"), std::string::npos) << message;
  EXPECT_NE(message.find("File name too long"), std::string::npos) << message;
  fs::remove(copy);
}

// fuzz_pcd: a first line of a tab only: PCL ends its header there and dereferenced null.
TEST(ReaderFindings, APcdHeaderLineOfBlanksIsRefusedByName) {
  const fs::path found = kFindings / "pcd_blank_first_line.pcd";
  EXPECT_NE(errorOf([&] { aom::scene::readOrganisedPcd(found.string()); }).find("a header line of blanks only"), std::string::npos);
}

// fuzz_checkpoint: a state.bin naming "\0\0\0\0\0\0\0cs" as an appended file of length -1: the name
// ends at the NUL for the system, so fs::remove got the run folder itself and threw filesystem_error.
TEST(ReaderFindings, ACheckpointNamingTheRunFolderAsAnAppendedFileIsRefusedByName) {
  const fs::path run = fs::temp_directory_path() / "aom_reader_findings_run";
  fs::remove_all(run);
  fs::create_directories(run / "checkpoint");
  std::ofstream(run / "config.yaml") << "seed: 1\n";
  // The target's input is byte 0 (mode) and the body; the store writes the header and the CRC.
  const std::string body = bytesOf(kFindings / "checkpoint_state_naming_the_run_folder.bin").substr(1);
  aom::StateReader in(body, "the found body");
  ASSERT_EQ(in.read<std::uint64_t>(), 1u);
  const std::string name = in.read<std::string>();
  ASSERT_NE(name.find('\0'), std::string::npos);
  aom::pipeline::CheckpointStore store(run.string());
  store.writeState("", "", {});
  store.waitForWrites();
  // The same name in a state the store wrote itself (header and CRC valid): refused, nothing removed.
  aom::pipeline::CheckpointStore writer(run.string());
  writer.writeState("", "", {name});
  writer.waitForWrites();
  EXPECT_NE(errorOf([&] { writer.readState(); }).find("names an appended file with a NUL byte in its name"), std::string::npos);
  EXPECT_TRUE(fs::is_directory(run / "checkpoint"));
  fs::remove_all(run);
}

// fuzz_pcd: PCL 1.13's PCDReader dereferences null on an empty file (a PCL bug); the header is checked first.
TEST(ReaderFindings, AnEmptyOrCutShortPcdIsRefusedByNameBeforePclReadsIt) {
  const fs::path found = kFindings / "pcd_empty.pcd";
  ASSERT_EQ(fs::file_size(found), 0u);
  EXPECT_NE(errorOf([&] { aom::scene::readOrganisedPcd(found.string()); }).find("not a readable PCD file (the header has no DATA line)"),
            std::string::npos);
  const fs::path cut = written("cut.pcd", "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 4\n"
                                          "HEIGHT 2\nPOINTS 8\nDATA binary\n0123456789");
  EXPECT_NE(errorOf([&] { aom::scene::readOrganisedPcd(cut.string()); }).find("the file is cut short"), std::string::npos);
  fs::remove(cut);
}

}  // namespace

namespace {

// fuzz_sweep_file: a base config whose name is longer than the file system
// allows made std::filesystem::is_regular_file throw (ENAMETOOLONG) out of the
// reader, which aom sweep did not expect; now it is a problem of the base key.
TEST(ReaderFindings, ASweepBaseNameTooLongForTheFileSystemIsAProblem) {
  const fs::path file = written("sweep_long_base.yaml", bytesOf(kFindings / "sweep_file_base_name_too_long.yaml"));
  aom::core::Problems problems;
  EXPECT_EQ(errorOf([&] { aom::sweep::loadSweepFile(file.string(), problems); }), "");
  bool named = false;
  for (const std::string& problem : problems.formatted())
    named = named || (problem.find("base") != std::string::npos && problem.find("File name too long") != std::string::npos);
  EXPECT_TRUE(named) << (problems.formatted().empty() ? "no problems" : problems.formatted().front());
}

}  // namespace

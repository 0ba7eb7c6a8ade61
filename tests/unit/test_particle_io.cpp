// The particle file (lib/io/particle_io.*): a bit-exact round trip of every
// field and attribute, and each validation error of read_particle_file
// (docs/model.md Sect. 11, docs/file-format.md).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <string>

#include "error.hpp"
#include "h5.hpp"
#include "particle_io.hpp"

using namespace dustsph;
namespace fs = std::filesystem;

namespace {

// A small particle set with a distinct value in every element.
ParticleFile sample(std::size_t n = 7, bool with_fragment = true) {
  ParticleFile pf;
  Particles& p = pf.particles;
  for (std::size_t i = 0; i < n; ++i) {
    p.id.push_back(1000 + 3 * i);
    p.body.push_back(std::int32_t(i % 2));
    for (int d = 0; d < 3; ++d) {
      p.pos[d].push_back(std::ldexp(1.0 + i, -d) / 3.0 - 0.01 * d);
      p.vel[d].push_back(-std::sqrt(2.0 + i + d));
    }
    p.mass.push_back(1.2303e-5 * (1 + i * 1e-3));
    p.density.push_back(700.0 + std::sqrt(double(i)));
    p.phi0.push_back(0.35 + i / 97.0);
    for (int c = 0; c < 6; ++c) p.stress[c].push_back(c * 10.0 - i / 7.0);
    p.clump.push_back(std::int64_t(i) - 1);
    if (with_fragment) p.fragment.push_back(std::int64_t(n - i));
  }
  pf.time = 0.0123456789;
  pf.step = 4242;
  pf.smoothing_length = 9.75e-3;
  pf.lattice_spacing = 2.6e-3;
  pf.parameters = "[lattice]\nspacing = 0.0026\n";
  Provenance a{"mkgrid", "v1-2-gabc", "mkgrid -o a.h5", "2024-01-01T00:00:00Z", "2024-01-01T00:00:01Z", -1, 2};
  Provenance b{"seedclumps", "v1-2-gabc", "seedclumps a.h5 -o b.h5 --set clumps.sigma=0.03",
               "2024-01-01T00:01:00Z", "2024-01-01T00:01:02Z", 7, 1};
  pf.provenance = {a, b};
  return pf;
}

std::string temp(const std::string& name) {
  std::string path = testing::TempDir() + "pio_" + name;
  fs::remove(path);
  fs::remove(xdmf_path(path));
  return path;
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// Writes a good file, then lets `edit` change it with the HDF5 API.
std::string broken(const std::string& name, const std::function<void(hid_t)>& edit) {
  std::string path = temp(name);
  write_particle_file(path, sample());
  h5::silence_errors();
  hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  EXPECT_GE(f, 0);
  edit(f);
  H5Fclose(f);
  return path;
}

void remove_link(hid_t f, const char* name) { EXPECT_GE(H5Ldelete(f, name, H5P_DEFAULT), 0) << name; }

void overwrite(hid_t f, const char* name, const std::vector<double>& v) {
  remove_link(f, name);
  h5::write(f, name, v, "x");
}

void expect_read_error(const std::string& path, const std::string& what) {
  try {
    read_particle_file(path);
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << "message: " << e.what();
    EXPECT_EQ(e.where(), path);
    return;
  }
  ADD_FAILURE() << "read_particle_file accepted " << path << " (expected '" << what << "')";
}

}  // namespace

TEST(ParticleIo, RoundTripIsBitExact) {
  std::string path = temp("roundtrip.h5");
  ParticleFile a = sample();
  write_particle_file(path, a);
  ParticleFile b = read_particle_file(path);
  const Particles &p = a.particles, &q = b.particles;
  ASSERT_EQ(q.size(), p.size());
  EXPECT_EQ(q.id, p.id);
  EXPECT_EQ(q.body, p.body);
  EXPECT_EQ(q.clump, p.clump);
  EXPECT_EQ(q.fragment, p.fragment);
  for (std::size_t i = 0; i < p.size(); ++i) {
    for (int d = 0; d < 3; ++d) {
      EXPECT_TRUE(same_bits(q.pos[d][i], p.pos[d][i]));
      EXPECT_TRUE(same_bits(q.vel[d][i], p.vel[d][i]));
    }
    for (int c = 0; c < 6; ++c) EXPECT_TRUE(same_bits(q.stress[c][i], p.stress[c][i])) << c;
    EXPECT_TRUE(same_bits(q.mass[i], p.mass[i]));
    EXPECT_TRUE(same_bits(q.density[i], p.density[i]));
    EXPECT_TRUE(same_bits(q.phi0[i], p.phi0[i]));
  }
  EXPECT_TRUE(same_bits(b.time, a.time));
  EXPECT_EQ(b.step, a.step);
  EXPECT_TRUE(same_bits(b.smoothing_length, a.smoothing_length));
  EXPECT_TRUE(same_bits(b.lattice_spacing, a.lattice_spacing));
  EXPECT_EQ(b.parameters, a.parameters);
  ASSERT_EQ(b.provenance.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    const Provenance &x = a.provenance[i], &y = b.provenance[i];
    EXPECT_EQ(y.tool, x.tool);
    EXPECT_EQ(y.version, x.version);
    EXPECT_EQ(y.command_line, x.command_line);
    EXPECT_EQ(y.start_time, x.start_time);
    EXPECT_EQ(y.end_time, x.end_time);
    EXPECT_EQ(y.seed, x.seed);
    EXPECT_EQ(y.threads, x.threads);
  }
}

TEST(ParticleIo, FragmentIsOptional) {
  std::string path = temp("nofragment.h5");
  write_particle_file(path, sample(5, false));
  ParticleFile b = read_particle_file(path);
  EXPECT_TRUE(b.particles.fragment.empty());
  EXPECT_EQ(b.particles.size(), 5u);
}

TEST(ParticleIo, EveryDatasetHasUnitsAndTheSidecarExists) {
  std::string path = temp("units.h5");
  write_particle_file(path, sample());
  h5::Handle f = h5::open_read(path);
  for (const char* name : {"id", "body", "position", "velocity", "mass", "density", "reference_filling_factor",
                           "deviatoric_stress", "clump", "fragment"}) {
    h5::Handle d(H5Dopen2(f, (std::string("/particles/") + name).c_str(), H5P_DEFAULT));
    ASSERT_TRUE(d.valid()) << name;
    EXPECT_TRUE(h5::has_attr(d, "units")) << name;
  }
  EXPECT_EQ(h5::get_attr_string(f, "format", path), kParticleFormat);
  EXPECT_EQ(h5::get_attr_int(f, "n_particles", path), 7);
  EXPECT_TRUE(fs::exists(xdmf_path(path)));
  // No temporary file is left beside the output.
  for (const auto& e : fs::directory_iterator(fs::path(path).parent_path()))
    EXPECT_EQ(e.path().filename().string().find("pio_units.h5.tmp-"), std::string::npos);
}

TEST(ParticleIo, MissingDataset) {
  for (const char* name : {"/particles/id", "/particles/mass", "/particles/position", "/particles/clump",
                           "/particles/deviatoric_stress"}) {
    SCOPED_TRACE(name);
    std::string path = broken("missing.h5", [&](hid_t f) { remove_link(f, name); });
    expect_read_error(path, std::string("missing dataset ") + name);
  }
}

TEST(ParticleIo, WrongShape) {
  std::string path = broken("shape1.h5", [](hid_t f) { overwrite(f, "/particles/mass", {1, 2, 3}); });
  expect_read_error(path, "dataset /particles/mass has shape 3, expected 7");
  path = broken("shape2.h5", [](hid_t f) {
    remove_link(f, "/particles/velocity");
    std::vector<double> v(14, 0.0);
    h5::write(f, "/particles/velocity", v.data(), {7, 2}, "m/s");
  });
  expect_read_error(path, "dataset /particles/velocity has shape 7 x 2, expected 7 x 3");
}

TEST(ParticleIo, NonFiniteValues) {
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  std::string path = broken("nan.h5", [&](hid_t f) { overwrite(f, "/particles/density", {1, 1, 1, nan, 1, 1, 1}); });
  expect_read_error(path, "dataset /particles/density holds a non-finite value for particle id 1009 (row 3)");
  path = broken("inf.h5", [&](hid_t f) {
    remove_link(f, "/particles/position");
    std::vector<double> v(21, 0.0);
    v[20] = -inf;
    h5::write(f, "/particles/position", v.data(), {7, 3}, "m");
  });
  expect_read_error(path, "dataset /particles/position holds a non-finite value for particle id 1018 (row 6), component z");
}

TEST(ParticleIo, NonPositiveMassOrDensity) {
  std::string path = broken("negmass.h5", [](hid_t f) { overwrite(f, "/particles/mass", {1, 1, -1e-5, 1, 1, 1, 1}); });
  expect_read_error(path, "dataset /particles/mass holds a non-positive value for particle id 1006 (row 2)");
  path = broken("zerodens.h5", [](hid_t f) { overwrite(f, "/particles/density", {1, 1, 1, 1, 1, 1, 0}); });
  expect_read_error(path, "dataset /particles/density holds a non-positive value for particle id 1018 (row 6)");
  path = broken("zerophi0.h5",
                [](hid_t f) { overwrite(f, "/particles/reference_filling_factor", {0, 1, 1, 1, 1, 1, 1}); });
  expect_read_error(path, "reference_filling_factor holds a non-positive value");
}

TEST(ParticleIo, NoParticles) {
  std::string path = temp("empty.h5");
  write_particle_file(path, sample(0, false));
  expect_read_error(path, "no particles (N = 0)");
}

TEST(ParticleIo, WrongFormatOrVersion) {
  std::string path = broken("format.h5", [](hid_t f) { h5::set_attr(f, "format", std::string("other-format")); });
  expect_read_error(path, "not a dustsph particle file");
  path = broken("noformat.h5", [](hid_t f) { H5Adelete(f, "format"); });
  expect_read_error(path, "not a dustsph particle file");
  path = broken("version.h5", [](hid_t f) { h5::set_attr(f, "format_version", std::int64_t(99)); });
  expect_read_error(path, "unsupported format version 99");
}

TEST(ParticleIo, DuplicateIds) {
  std::string path = broken("dupid.h5", [](hid_t f) {
    remove_link(f, "/particles/id");
    h5::write(f, "/particles/id", std::vector<std::uint64_t>{1, 2, 3, 4, 5, 6, 3}, "1");
  });
  expect_read_error(path, "duplicate ids");
}

TEST(ParticleIo, WrongDatasetType) {
  std::string path = broken("inttype.h5", [](hid_t f) {
    remove_link(f, "/particles/mass");
    h5::write(f, "/particles/mass", std::vector<std::int64_t>{1, 1, 1, 1, 1, 1, 1}, "kg");
  });
  expect_read_error(path, "dataset /particles/mass has the wrong type");
}

TEST(ParticleIo, NotHdf5OrMissing) {
  std::string path = temp("text.h5");
  std::ofstream(path) << "this is not HDF5\n";
  expect_read_error(path, "not an HDF5 file");
  expect_read_error(temp("absent.h5"), "no such file");
  std::string dir = temp("adir.h5");
  fs::create_directory(dir);
  expect_read_error(dir, "is a directory");
}

TEST(ParticleIo, CheckOutput) {
  std::string path = temp("exists.h5");
  write_particle_file(path, sample());
  EXPECT_THROW(check_output(path, false, {}), Error);
  EXPECT_NO_THROW(check_output(path, true, {}));
  EXPECT_THROW(check_output(path, true, {path}), Error);  // the output would overwrite the input
  EXPECT_THROW(check_output(temp("x.xmf"), true, {}), UsageError);
  EXPECT_THROW(check_output(testing::TempDir() + "no-such-dir/out.h5", false, {}), Error);
}

TEST(ParticleIo, FailedWriteLeavesNothing) {
  std::string path = temp("failed.h5");
  EXPECT_THROW(write_particle_file(path, sample(), [](hid_t) { throw Error("stop here"); }), Error);
  EXPECT_FALSE(fs::exists(path));
  for (const auto& e : fs::directory_iterator(fs::path(path).parent_path()))
    EXPECT_EQ(e.path().filename().string().find("pio_failed.h5.tmp-"), std::string::npos);
}

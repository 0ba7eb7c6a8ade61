// Scene files (lib/core/scene.*): strictness, --set, precedence and the
// round trip of the effective parameters (docs/model.md Sect. 10).
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <functional>
#include <string>

#include "error.hpp"
#include "scene.hpp"

using namespace dustsph;

namespace {

// Runs f, which must throw dustsph::Error whose message contains `what` and
// whose location contains `where`.
void expect_error(const std::function<void()>& f, const std::string& what, const std::string& where) {
  try {
    f();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << "message: " << e.what();
    EXPECT_NE(e.where().find(where), std::string::npos) << "where: " << e.where();
    return;
  }
  ADD_FAILURE() << "no dustsph::Error thrown (expected '" << what << "')";
}

// A scene file in the test's temporary folder.
std::string write_file(const std::string& name, const std::string& text) {
  std::string path = testing::TempDir() + name;
  std::ofstream(path) << text;
  return path;
}

}  // namespace

TEST(Scene, DefaultsAreTheKeyTable) {
  Scene s;
  EXPECT_EQ(s.real("lattice.spacing"), 2.6e-3);
  EXPECT_EQ(s.real("sph.smoothing_length"), 9.75e-3);
  EXPECT_EQ(s.integer("clumps.seed"), 1);
  EXPECT_EQ(s.string("clumps.policy"), "error");
  EXPECT_TRUE(s.boolean("material.plasticity"));
  EXPECT_EQ(s.reals("box.size"), (std::vector<double>{0.1, 0.02, 0.02}));
  EXPECT_TRUE(s.is_default("lattice.spacing"));
}

TEST(Scene, UnknownKeyNamesKeyAndFile) {
  Scene s;
  expect_error([&] { s.merge_text("[lattice]\nspacin = 1e-3\n", "a.toml"); }, "unknown key 'lattice.spacin'",
               "a.toml:2");
}

TEST(Scene, KeyInUnknownSectionNamesSectionAndFile) {
  Scene s;
  expect_error([&] { s.merge_text("\n[latice]\nspacing = 1e-3\n", "b.toml"); }, "unknown key 'latice'",
               "b.toml:2");
  // A known leaf name at the top level is no key either.
  expect_error([&] { s.merge_text("spacing = 1e-3\n", "c.toml"); }, "unknown key 'spacing'", "c.toml:1");
}

TEST(Scene, WrongTypeNamesKeyAndFile) {
  Scene s;
  expect_error([&] { s.merge_text("[lattice]\nspacing = \"fine\"\n", "d.toml"); },
               "key 'lattice.spacing' must be a number", "d.toml:2");
  expect_error([&] { s.merge_text("[clumps]\nseed = 1.5\n", "d.toml"); }, "key 'clumps.seed' must be an integer",
               "d.toml:2");
  expect_error([&] { s.merge_text("[material]\nplasticity = 1\n", "d.toml"); },
               "key 'material.plasticity' must be a boolean", "d.toml:2");
  expect_error([&] { s.merge_text("[box]\nsize = 0.1\n", "d.toml"); }, "key 'box.size' must be an array",
               "d.toml:2");
  expect_error([&] { s.merge_text("[scene]\ngeometry = \"torus\"\n", "d.toml"); },
               "key 'scene.geometry' must be one of", "d.toml:2");
}

TEST(Scene, OutOfRangeNamesKeyAndFile) {
  Scene s;
  expect_error([&] { s.merge_text("[lattice]\nspacing = 0.0\n", "e.toml"); }, "key 'lattice.spacing' must be in (0",
               "e.toml:2");
  expect_error([&] { s.merge_text("[clumps]\nsigma = -0.01\n", "e.toml"); }, "key 'clumps.sigma' must be in [0",
               "e.toml:2");
  expect_error([&] { s.merge_text("[material]\nphi_i = 1.0\n", "e.toml"); }, "key 'material.phi_i'", "e.toml:2");
  expect_error([&] { s.merge_text("[run]\nsnapshots = [0.01, -1]\n", "e.toml"); }, "key 'run.snapshots'",
               "e.toml:2");
  // A failed merge leaves the value it had.
  EXPECT_EQ(s.real("lattice.spacing"), 2.6e-3);
}

TEST(Scene, DuplicateKeyInFileNamesTheFile) {
  std::string path = write_file("dup.toml", "[lattice]\nspacing = 1e-3\nspacing = 2e-3\n");
  Scene s;
  expect_error([&] { s.merge_file(path); }, "spacing", path + ":3");
}

TEST(Scene, MissingFileIsAnError) {
  Scene s;
  expect_error([&] { s.merge_file(testing::TempDir() + "no-such-scene.toml"); }, "no such scene file",
               "no-such-scene.toml");
  // A directory opens as an empty stream; it must not read as an empty scene.
  expect_error([&] { s.merge_file(testing::TempDir()); }, "is a directory", testing::TempDir());
}

TEST(Scene, SetEachType) {
  Scene s;
  s.set("lattice.spacing=1.5e-3");
  EXPECT_EQ(s.real("lattice.spacing"), 1.5e-3);
  s.set("target.radius=1");  // an integer literal for a real key
  EXPECT_EQ(s.real("target.radius"), 1.0);
  s.set("clumps.seed=42");
  EXPECT_EQ(s.integer("clumps.seed"), 42);
  s.set("material.plasticity=false");
  EXPECT_FALSE(s.boolean("material.plasticity"));
  s.set("material.model=elastic");  // a bare string
  EXPECT_EQ(s.string("material.model"), "elastic");
  s.set("clumps.policy=\"clip\"");  // a quoted string
  EXPECT_EQ(s.string("clumps.policy"), "clip");
  s.set("run.snapshots=[0.01, 0.02, 3]");
  EXPECT_EQ(s.reals("run.snapshots"), (std::vector<double>{0.01, 0.02, 3.0}));
  EXPECT_EQ(s.origin("clumps.seed"), "--set");
  EXPECT_FALSE(s.is_default("clumps.seed"));
}

TEST(Scene, SetErrors) {
  Scene s;
  expect_error([&] { s.set("lattice.spacing=abc"); }, "key 'lattice.spacing' must be a number", "--set");
  expect_error([&] { s.set("no.such=1"); }, "unknown key 'no.such'", "--set");
  expect_error([&] { s.set("clumps.seed=-1"); }, "key 'clumps.seed' must be in", "--set");
  expect_error([&] { s.set("material.model=plastic"); }, "must be one of", "--set");
  EXPECT_THROW(s.set("lattice.spacing"), UsageError);
  EXPECT_THROW(s.set("=1"), UsageError);
}

TEST(Scene, LaterSourcesWin) {
  Scene s;
  s.merge_text("[lattice]\nspacing = 3e-3\n[target]\nradius = 0.2\n", "input file");
  s.merge_text("[lattice]\nspacing = 4e-3\n", "config.toml");
  s.set("lattice.spacing=5e-3");
  EXPECT_EQ(s.real("lattice.spacing"), 5e-3);
  EXPECT_EQ(s.real("target.radius"), 0.2);
  EXPECT_EQ(s.origin("target.radius"), "input file");
}

TEST(Scene, ToTomlRoundTripsEveryKey) {
  Scene a;
  a.set("lattice.spacing=0.1");  // not exact in binary: needs 17 digits
  a.set("clumps.sigma=0.030000000000000002");
  a.set("material.model=elastic");
  a.set("clumps.seed=123456789012");
  a.set("run.snapshots=[1e-3, 0.1, 0.3]");
  a.set("run.checkpoint_interval=1e300");
  a.set("material.plasticity=false");
  Scene b;
  b.merge_text(a.to_toml(), "round trip");
  for (const auto& k : Scene::keys()) EXPECT_EQ(a.literal(k.name), b.literal(k.name)) << k.name;
  EXPECT_EQ(b.real("clumps.sigma"), 0.030000000000000002);
  EXPECT_NE(b.real("clumps.sigma"), 0.03);
  EXPECT_EQ(a.to_toml(), b.to_toml());
}

TEST(Scene, LinkedDefaultFollowsSmoothingLength) {
  Scene a;
  EXPECT_EQ(a.real("fof.linking_length"), a.real("sph.smoothing_length"));
  a.set("sph.smoothing_length=0.02");
  EXPECT_EQ(a.real("fof.linking_length"), 0.02);
  // Written out and read back, the default stays linked ...
  Scene b;
  b.merge_text(a.to_toml(), "stored");
  b.set("sph.smoothing_length=0.03");
  EXPECT_EQ(b.real("fof.linking_length"), 0.03);
  // ... and a value that was set stays set.
  Scene c;
  c.set("fof.linking_length=0.005");
  Scene d;
  d.merge_text(c.to_toml(), "stored");
  d.set("sph.smoothing_length=0.03");
  EXPECT_EQ(d.real("fof.linking_length"), 0.005);
}

TEST(Scene, EveryKeyIsDocumented) {
  for (const auto& k : Scene::keys()) {
    EXPECT_GT(std::string(k.doc).size(), 5u) << k.name;
    EXPECT_NE(std::string(k.name).find('.'), std::string::npos) << k.name;
    EXPECT_NO_THROW(Scene::spec(k.name));
  }
  EXPECT_THROW(Scene::spec("lattice.nothing"), Error);
}

#include "particle_io.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "error.hpp"

namespace fs = std::filesystem;

namespace dustsph {
namespace {

// Checks a dataset's shape is N or N x cols.
void require_shape(hid_t f, const std::string& name, hsize_t n, hsize_t cols, const std::string& file) {
  auto dims = h5::shape(f, name);
  if (dims.empty()) throw Error("missing dataset " + name, file);
  bool ok = cols == 1 ? (dims.size() == 1 && dims[0] == n) : (dims.size() == 2 && dims[0] == n && dims[1] == cols);
  if (!ok) {
    std::string got;
    for (auto d : dims) got += (got.empty() ? "" : " x ") + std::to_string(d);
    throw Error("dataset " + name + " has shape " + got + ", expected " + std::to_string(n) +
                    (cols == 1 ? "" : " x " + std::to_string(cols)),
                file);
  }
}

// Where element i of an N x cols dataset sits: the particle's row, its id
// and, for a vector or tensor, the component (file order, docs/file-format.md).
std::string element_at(std::size_t i, std::size_t cols, const std::vector<std::uint64_t>& ids) {
  static const char* vec[] = {"x", "y", "z"};
  static const char* ten[] = {"xx", "xy", "xz", "yy", "yz", "zz"};
  const std::size_t row = i / cols, col = i % cols;
  std::string at = row < ids.size() ? "particle id " + std::to_string(ids[row]) + " (row " + std::to_string(row) + ")"
                                    : "row " + std::to_string(row);
  if (cols == 3) at += ", component " + std::string(vec[col]);
  if (cols == 6) at += ", component " + std::string(ten[col]);
  return at;
}

void require_finite(const std::vector<double>& v, const std::string& name, const std::string& file,
                    const std::vector<std::uint64_t>& ids, std::size_t cols = 1) {
  for (std::size_t i = 0; i < v.size(); ++i)
    if (!std::isfinite(v[i]))
      throw Error("dataset " + name + " holds a non-finite value for " + element_at(i, cols, ids), file);
}

void require_positive(const std::vector<double>& v, const std::string& name, const std::string& file,
                      const std::vector<std::uint64_t>& ids) {
  for (std::size_t i = 0; i < v.size(); ++i)
    if (!(v[i] > 0))
      throw Error("dataset " + name + " holds a non-positive value for " + element_at(i, 1, ids), file);
}

// Splits an N x k row-major array into k component arrays.
template <std::size_t K>
void split(const std::vector<double>& flat, std::array<std::vector<double>, K>& out, std::size_t n) {
  for (std::size_t c = 0; c < K; ++c) {
    out[c].resize(n);
    for (std::size_t i = 0; i < n; ++i) out[c][i] = flat[i * K + c];
  }
}

// Writes k component arrays as one N x k dataset.
template <std::size_t K>
void write_components(hid_t g, const std::string& name, const std::array<std::vector<double>, K>& in,
                      const std::string& units) {
  const double* columns[K];
  for (std::size_t c = 0; c < K; ++c) columns[c] = in[c].data();
  h5::write_columns(g, name, columns, K, in[0].size(), units);
}

std::string temp_beside(const std::string& path) {
  return path + ".tmp-" + std::to_string(::getpid());
}

void write_xdmf(const std::string& xmf, const std::string& h5name, const Particles& p, double time) {
  std::ofstream o(xmf);
  if (!o) throw Error("cannot write file", xmf);
  std::size_t n = p.size();
  auto item = [&](const std::string& ds, const char* type, int prec, std::size_t cols) {
    std::ostringstream s;
    s << "<DataItem Dimensions=\"" << n << (cols > 1 ? " " + std::to_string(cols) : "") << "\" NumberType=\"" << type
      << "\" Precision=\"" << prec << "\" Format=\"HDF\">" << h5name << ":/particles/" << ds << "</DataItem>";
    return s.str();
  };
  auto attr = [&](const std::string& name, const char* center, const std::string& data) {
    o << "   <Attribute Name=\"" << name << "\" AttributeType=\"" << center << "\" Center=\"Node\">\n    " << data
      << "\n   </Attribute>\n";
  };
  o << "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n <Domain>\n  <Grid Name=\"particles\" GridType=\"Uniform\">\n";
  o << "   <Time Value=\"" << time << "\"/>\n";
  o << "   <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << n << "\" NodesPerElement=\"1\"/>\n";
  o << "   <Geometry GeometryType=\"XYZ\">\n    " << item("position", "Float", 8, 3) << "\n   </Geometry>\n";
  attr("velocity", "Vector", item("velocity", "Float", 8, 3));
  attr("mass", "Scalar", item("mass", "Float", 8, 1));
  attr("density", "Scalar", item("density", "Float", 8, 1));
  attr("reference_filling_factor", "Scalar", item("reference_filling_factor", "Float", 8, 1));
  attr("deviatoric_stress", "Tensor6", item("deviatoric_stress", "Float", 8, 6));
  attr("id", "Scalar", item("id", "UInt", 8, 1));
  attr("body", "Scalar", item("body", "Int", 4, 1));
  attr("clump", "Scalar", item("clump", "Int", 8, 1));
  if (!p.fragment.empty()) attr("fragment", "Scalar", item("fragment", "Int", 8, 1));
  o << "  </Grid>\n </Domain>\n</Xdmf>\n";
  if (!o) throw Error("cannot write file", xmf);
}

}  // namespace

void write_provenance(hid_t file, const std::vector<Provenance>& records) {
  h5::Handle g = h5::create_group(file, "provenance");
  for (std::size_t i = 0; i < records.size(); ++i) {
    const Provenance& r = records[i];
    char name[64];
    std::snprintf(name, sizeof name, "%03zu_%s", i, r.tool.c_str());
    h5::Handle s = h5::create_group(g, name);
    h5::set_attr(s, "tool", r.tool);
    h5::set_attr(s, "version", r.version);
    h5::set_attr(s, "command_line", r.command_line);
    h5::set_attr(s, "start_time", r.start_time);
    h5::set_attr(s, "end_time", r.end_time);
    h5::set_attr(s, "seed", r.seed);
    h5::set_attr(s, "threads", r.threads);
  }
}

std::string xdmf_path(const std::string& h5_path) {
  fs::path p(h5_path);
  return p.replace_extension(".xmf").string();
}

void check_output(const std::string& path, bool force, const std::vector<std::string>& inputs) {
  if (path.empty()) throw UsageError("no output file given (-o OUTPUT)");
  // The sidecar is the output with .xmf: an output named *.xmf would be
  // overwritten by its own sidecar.
  if (xdmf_path(path) == path) throw UsageError("the output must not end in .xmf (that name is its sidecar's)", path);
  for (const auto& in : inputs) {
    std::error_code ec;
    if (fs::exists(path) && fs::equivalent(path, in, ec))
      throw Error("the output would overwrite the input", path);
  }
  if (fs::exists(path) && !force) throw Error("output exists; use --force to overwrite it", path);
  fs::path dir = fs::path(path).parent_path();
  if (dir.empty()) dir = ".";
  if (!fs::is_directory(dir)) throw Error("output folder does not exist", dir.string());
  if (::access(dir.c_str(), W_OK) != 0) throw Error("output folder is not writable", dir.string());
}

void write_atomically(const std::string& path, const std::function<void(const std::string&)>& fill) {
  std::string tmp = temp_beside(path);
  try {
    fill(tmp);
    fs::rename(tmp, path);
  } catch (...) {
    std::error_code ec;
    fs::remove(tmp, ec);
    throw;
  }
}

ParticleFile read_particle_file(const std::string& path) {
  h5::Handle f = h5::open_read(path);
  ParticleFile pf;
  if (!h5::has_attr(f, "format") || h5::get_attr_string(f, "format", path) != kParticleFormat)
    throw Error(std::string("not a dustsph particle file (root attribute 'format' is not '") + kParticleFormat + "')", path);
  std::int64_t version = h5::get_attr_int(f, "format_version", path);
  if (version != kParticleFormatVersion)
    throw Error("unsupported format version " + std::to_string(version) + " (this build reads version " +
                    std::to_string(kParticleFormatVersion) + ")",
                path);
  pf.time = h5::get_attr_double(f, "time", path);
  pf.step = h5::get_attr_int(f, "step", path);
  pf.smoothing_length = h5::get_attr_double(f, "smoothing_length", path);
  pf.lattice_spacing = h5::get_attr_double(f, "lattice_spacing", path);

  auto id_dims = h5::shape(f, "/particles/id");
  if (id_dims.empty()) throw Error("missing dataset /particles/id", path);
  if (id_dims.size() != 1) throw Error("dataset /particles/id must be one-dimensional", path);
  hsize_t n = id_dims[0];
  if (n == 0) throw Error("the file holds no particles (N = 0)", path);

  require_shape(f, "/particles/body", n, 1, path);
  require_shape(f, "/particles/position", n, 3, path);
  require_shape(f, "/particles/velocity", n, 3, path);
  require_shape(f, "/particles/mass", n, 1, path);
  require_shape(f, "/particles/density", n, 1, path);
  require_shape(f, "/particles/reference_filling_factor", n, 1, path);
  require_shape(f, "/particles/deviatoric_stress", n, 6, path);
  require_shape(f, "/particles/clump", n, 1, path);

  Particles& p = pf.particles;
  std::vector<double> flat;
  h5::read(f, "/particles/id", p.id, path);
  h5::read(f, "/particles/body", p.body, path);
  h5::read(f, "/particles/position", flat, path);
  require_finite(flat, "/particles/position", path, p.id, 3);
  split(flat, p.pos, n);
  h5::read(f, "/particles/velocity", flat, path);
  require_finite(flat, "/particles/velocity", path, p.id, 3);
  split(flat, p.vel, n);
  h5::read(f, "/particles/mass", p.mass, path);
  require_finite(p.mass, "/particles/mass", path, p.id);
  require_positive(p.mass, "/particles/mass", path, p.id);
  h5::read(f, "/particles/density", p.density, path);
  require_finite(p.density, "/particles/density", path, p.id);
  require_positive(p.density, "/particles/density", path, p.id);
  h5::read(f, "/particles/reference_filling_factor", p.phi0, path);
  require_finite(p.phi0, "/particles/reference_filling_factor", path, p.id);
  require_positive(p.phi0, "/particles/reference_filling_factor", path, p.id);
  h5::read(f, "/particles/deviatoric_stress", flat, path);
  require_finite(flat, "/particles/deviatoric_stress", path, p.id, 6);
  split(flat, p.stress, n);
  h5::read(f, "/particles/clump", p.clump, path);
  if (h5::exists(f, "/particles/fragment")) {
    require_shape(f, "/particles/fragment", n, 1, path);
    h5::read(f, "/particles/fragment", p.fragment, path);
  }
  for (auto [name, v] : {std::pair{"/particles/compaction_density", &p.yield_density_plus},
                         std::pair{"/particles/tension_density", &p.yield_density_minus},
                         std::pair{"/particles/yield_bulk_modulus", &p.yield_modulus}}) {
    if (!h5::exists(f, name)) continue;
    require_shape(f, name, n, 1, path);
    h5::read(f, name, *v, path);
    require_finite(*v, name, path, p.id);
    require_positive(*v, name, path, p.id);
  }
  for (auto b : p.body)
    if (b < 0) throw Error("dataset /particles/body holds a negative body index", path);
  {
    std::vector<std::uint64_t> ids = p.id;
    std::sort(ids.begin(), ids.end());
    if (std::adjacent_find(ids.begin(), ids.end()) != ids.end())
      throw Error("dataset /particles/id holds duplicate ids", path);
  }
  if (!std::isfinite(pf.time) || !(pf.smoothing_length > 0) || !(pf.lattice_spacing > 0))
    throw Error("root attributes time, smoothing_length, lattice_spacing must be finite and positive", path);

  if (h5::exists(f, "/parameters")) {
    h5::Handle g = h5::open_group(f, "/parameters", path);
    pf.parameters = h5::get_attr_string(g, "toml", path);
  }
  if (h5::exists(f, "/provenance")) {
    h5::Handle g = h5::open_group(f, "/provenance", path);
    for (const auto& name : h5::members(g)) {
      h5::Handle s = h5::open_group(g, name, path);
      Provenance r;
      r.tool = h5::get_attr_string(s, "tool", path);
      r.version = h5::get_attr_string(s, "version", path);
      r.command_line = h5::get_attr_string(s, "command_line", path);
      r.start_time = h5::get_attr_string(s, "start_time", path);
      r.end_time = h5::get_attr_string(s, "end_time", path);
      r.seed = h5::get_attr_int(s, "seed", path);
      r.threads = h5::get_attr_int(s, "threads", path);
      pf.provenance.push_back(r);
    }
  }
  return pf;
}

void write_particle_file(const std::string& path, const ParticleFile& pf, const ExtraWriter& extra) {
  write_particle_file(path, pf, pf.provenance, extra);
}

void write_particle_file(const std::string& path, const ParticleFile& pf, const std::vector<Provenance>& provenance,
                         const ExtraWriter& extra) {
  const Particles& p = pf.particles;
  std::size_t n = p.size();
  std::string h5name = fs::path(path).filename().string();
  write_atomically(path, [&](const std::string& tmp) {
    h5::Handle f = h5::create(tmp);
    h5::set_attr(f, "format", std::string(kParticleFormat));
    h5::set_attr(f, "format_version", kParticleFormatVersion);
    h5::set_attr(f, "time", pf.time);
    h5::set_attr(f, "step", pf.step);
    h5::set_attr(f, "smoothing_length", pf.smoothing_length);
    h5::set_attr(f, "lattice_spacing", pf.lattice_spacing);
    h5::set_attr(f, "n_particles", std::int64_t(n));
    {
      h5::Handle g = h5::create_group(f, "particles");
      h5::write(g, "id", p.id, "1");
      h5::write(g, "body", p.body, "1");
      write_components(g, "position", p.pos, "m");
      write_components(g, "velocity", p.vel, "m/s");
      h5::write(g, "mass", p.mass, "kg");
      h5::write(g, "density", p.density, "kg/m^3");
      h5::write(g, "reference_filling_factor", p.phi0, "1");
      write_components(g, "deviatoric_stress", p.stress, "Pa");
      h5::write(g, "clump", p.clump, "1");
      if (!p.fragment.empty()) h5::write(g, "fragment", p.fragment, "1");
      if (!p.yield_density_plus.empty()) h5::write(g, "compaction_density", p.yield_density_plus, "kg/m^3");
      if (!p.yield_density_minus.empty()) h5::write(g, "tension_density", p.yield_density_minus, "kg/m^3");
      if (!p.yield_modulus.empty()) h5::write(g, "yield_bulk_modulus", p.yield_modulus, "Pa");
    }
    {
      h5::Handle g = h5::create_group(f, "parameters");
      h5::set_attr(g, "toml", pf.parameters);
    }
    write_provenance(f, provenance);
    if (extra) extra(f);
    if (H5Fflush(f, H5F_SCOPE_GLOBAL) < 0) throw Error("cannot write file", tmp);
  });
  write_atomically(xdmf_path(path), [&](const std::string& tmp) { write_xdmf(tmp, h5name, p, pf.time); });
}

}  // namespace dustsph

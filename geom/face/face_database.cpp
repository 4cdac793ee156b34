#include "geom/face/face_database.h"

#include "base/thread_pool.h"

#include <cmath>
#include <cstdio>
#include <cstring>
#include <thread>

#include "geom/face/exaggerate.h"
#include "geom/face/face_sample.h"
#include "geom/face/expressions.h"
#include "base/file.h"
#include "base/hash.h"
#include "base/rng.h"

namespace s2f::geom {

namespace {

Eigen::MatrixXd draw_identities(uint64_t seed, int n, int dims) {
  Rng rng(seed);
  Eigen::MatrixXd W(n, dims);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < dims; ++j) W(i, j) = rng.normal();
  return W;
}

}  // namespace

void face_database_levels(const IctModel& ict, const ExaggerateData& ex, const FaceDatabaseSpec& spec,
                          const Eigen::VectorXd& identity, const Eigen::VectorXd& expression,
                          const std::function<float*(int level)>& out) {
  const Eigen::MatrixXd X = ict_synthesize(ict, identity, expression);
  Eigen::MatrixXd Y;
  for (size_t l = 0; l < spec.exaggeration.size(); ++l) {
    if (l > 0) exaggerate(ex, X, spec.exaggeration[l], Y);
    const Eigen::MatrixXd& V = l == 0 ? X : Y;
    float* dst = out(int(l));
    for (int i = 0; i < kTemplateVertices; ++i)
      for (int k = 0; k < 3; ++k) dst[3 * i + k] = float(V(i, k));
  }
}

bool face_database_build(const IctModel& ict, const FaceDatabaseSpec& spec, FaceDatabase& db,
                         std::string& error, const Progress& progress, int threads) {
  if (spec.n_identities <= 0 || spec.exaggeration.empty() || spec.exaggeration[0] != 1.0) {
    error = "face_database_build: need identities and exaggeration levels starting at 1";
    return false;
  }
  const auto& recipes = expression_recipes();
  std::vector<Eigen::VectorXd> expr(recipes.size());
  for (size_t e = 0; e < recipes.size(); ++e)
    if (!expression_weights(ict, recipes[e], expr[e], error)) return false;

  ExaggerateData ex;
  if (!face_sample_exaggeration(ict, ex, error)) return false;

  FaceDatabase out;
  out.spec = spec;
  const int levels = int(spec.exaggeration.size());
  out.n_rows = spec.n_identities * levels;
  out.n_expressions = int(recipes.size());
  out.n_coords = 3L * kTemplateVertices;
  out.identity_weights = draw_identities(spec.seed, spec.n_identities, ict.n_identity);
  out.vertices.assign(size_t(out.n_meshes()) * size_t(out.n_coords), 0.f);

  const int jobs = spec.n_identities * out.n_expressions;
  std::vector<int> done(size_t(std::max(1, threads)), 0);
  auto work = [&](int t) {
    for (int job = t; job < jobs; job += threads) {
      const int id = job / out.n_expressions, e = job % out.n_expressions;
      face_database_levels(ict, ex, spec, out.identity_weights.row(id).transpose(), expr[size_t(e)], [&](int l) {
        return out.vertices.data() + (long(out.row(id, l)) * out.n_expressions + e) * out.n_coords;
      });
      if (t == 0 && progress) {
        done[0] = job + 1;
        progress("meshes", double(done[0]) / jobs);
      }
    }
  };
  threads = std::max(1, threads);
  run_threads(threads, work);
  for (float x : out.vertices)
    if (!std::isfinite(x)) {
      error = "face_database_build: a mesh came out non-finite";
      return false;
    }
  db = std::move(out);
  return true;
}

std::vector<InterpolatedFace> face_database_interpolations(const FaceDatabase& db) {
  Rng rng(db.spec.seed ^ 0x5eed1e55ull);
  std::vector<InterpolatedFace> faces(size_t(std::max(0, db.spec.n_interpolated)));
  for (auto& f : faces) {
    f.row_a = rng.uniform_int(db.n_rows);
    f.expr_a = rng.uniform_int(db.n_expressions);
    f.row_b = rng.uniform_int(db.n_rows);
    f.expr_b = rng.uniform_int(db.n_expressions);
    f.t_id = float(rng.uniform());
    f.t_ex = float(rng.uniform());
  }
  return faces;
}

namespace {

constexpr char kPackMagic[8] = {'S', '2', 'F', 'M', 'E', 'S', 'H', '1'};

struct PackHeader {
  char magic[8];
  uint32_t version, n_rows, n_expressions, n_levels;
  uint64_t n_coords, seed;
  int32_t n_identities, n_interpolated;
  double exaggeration[8];
};

}  // namespace

bool write_mesh_pack(const std::string& path, const FaceDatabase& db, std::string& error) {
  if (db.spec.exaggeration.size() > 8) {
    error = path + ": at most 8 exaggeration levels fit the pack header";
    return false;
  }
  PackHeader h{};
  std::memcpy(h.magic, kPackMagic, 8);
  h.version = 1;
  h.n_rows = uint32_t(db.n_rows);
  h.n_expressions = uint32_t(db.n_expressions);
  h.n_levels = uint32_t(db.spec.exaggeration.size());
  h.n_coords = uint64_t(db.n_coords);
  h.seed = db.spec.seed;
  h.n_identities = db.spec.n_identities;
  h.n_interpolated = db.spec.n_interpolated;
  for (size_t l = 0; l < db.spec.exaggeration.size(); ++l) h.exaggeration[l] = db.spec.exaggeration[l];
  const size_t bytes = db.vertices.size() * sizeof(float);
  const uint64_t sum = file_checksum(db.vertices.data(), bytes);
  return write_file_atomically(
      path,
      [&](FILE* f) {
        return std::fwrite(&h, sizeof h, 1, f) == 1 && std::fwrite(db.vertices.data(), 1, bytes, f) == bytes &&
               std::fwrite(&sum, sizeof sum, 1, f) == 1;
      },
      error);
}

namespace {

// Opens the pack, checks header and size, fills db's settings; f stays open at the data.
bool open_pack(const std::string& path, FILE*& f, FaceDatabase& db, std::string& error) {
  f = std::fopen(path.c_str(), "rb");
  if (!f) {
    error = path + ": cannot open (build it with `sketch2face db build`)";
    return false;
  }
  auto fail = [&](const std::string& why) {
    std::fclose(f);
    f = nullptr;
    error = path + ": " + why;
    return false;
  };
  PackHeader h;
  if (std::fread(&h, sizeof h, 1, f) != 1) return fail("truncated header");
  if (std::memcmp(h.magic, kPackMagic, 8) != 0 || h.version != 1)
    return fail("not a sketch2face mesh pack (bad magic or version)");
  if (h.n_levels == 0 || h.n_levels > 8 || h.n_identities <= 0 ||
      h.n_rows != uint32_t(h.n_identities) * h.n_levels || h.n_expressions == 0 ||
      h.n_expressions > 1000 || h.n_coords != 3ull * kTemplateVertices)
    return fail("inconsistent header (rows, levels, expressions or vertex count)");
  std::fseek(f, 0, SEEK_END);
  const long size = std::ftell(f);
  const size_t n_floats = size_t(h.n_rows) * h.n_expressions * h.n_coords;
  const size_t need = sizeof h + n_floats * sizeof(float) + sizeof(uint64_t);
  if (size < 0 || size_t(size) != need)
    return fail("size " + std::to_string(size) + " bytes, expected " + std::to_string(need) +
                (size_t(size) < need ? " (truncated)" : ""));
  std::fseek(f, long(sizeof h), SEEK_SET);
  db = FaceDatabase{};
  db.spec.seed = h.seed;
  db.spec.n_identities = h.n_identities;
  db.spec.n_interpolated = h.n_interpolated;
  db.spec.exaggeration.assign(h.exaggeration, h.exaggeration + h.n_levels);
  db.n_rows = int(h.n_rows);
  db.n_expressions = int(h.n_expressions);
  db.n_coords = long(h.n_coords);
  db.identity_weights = draw_identities(h.seed, h.n_identities, 100);
  return true;
}

}  // namespace

bool read_mesh_pack_header(const std::string& path, FaceDatabase& db, std::string& error) {
  FILE* f = nullptr;
  if (!open_pack(path, f, db, error)) return false;
  std::fclose(f);
  return true;
}

bool read_mesh_pack(const std::string& path, FaceDatabase& db, std::string& error) {
  FILE* f = nullptr;
  FaceDatabase out;
  if (!open_pack(path, f, out, error)) return false;
  const size_t n_floats = size_t(out.n_meshes()) * size_t(out.n_coords);
  out.vertices.resize(n_floats);
  uint64_t sum = 0;
  const bool ok = std::fread(out.vertices.data(), sizeof(float), n_floats, f) == n_floats &&
                  std::fread(&sum, sizeof sum, 1, f) == 1;
  std::fclose(f);
  if (!ok) {
    error = path + ": read failed";
    return false;
  }
  if (!file_checksum_ok(out.vertices.data(), n_floats * sizeof(float), sum)) {
    error = path + ": checksum mismatch (corrupt file)";
    return false;
  }
  db = std::move(out);
  return true;
}

bool check_mesh_pack(const std::string& path, std::string& error) {
  FILE* f = nullptr;
  FaceDatabase meta;
  if (!open_pack(path, f, meta, error)) return false;
  const size_t body = size_t(meta.n_meshes()) * size_t(meta.n_coords) * sizeof(float);
  uint64_t sum = 0;
  std::vector<unsigned char> buf(size_t(4) << 20);
  // One pass over the body: hash64 (packs written now), or fnv1a64 (written before).
  auto pass = [&](bool fnv, uint64_t& out) {
    if (std::fseek(f, long(sizeof(PackHeader)), SEEK_SET) != 0) return false;
    Hash64State h;
    hash64_init(h);
    uint64_t v = 0xcbf29ce484222325ull;
    for (size_t left = body; left > 0;) {
      const size_t n = std::min(left, buf.size());
      if (std::fread(buf.data(), 1, n, f) != n) return false;
      if (fnv) v = fnv1a64(buf.data(), n, v);
      else hash64_update(h, buf.data(), n);
      left -= n;
    }
    out = fnv ? v : hash64_final(h);
    return fnv || std::fread(&sum, sizeof sum, 1, f) == 1;
  };
  uint64_t got = 0, got_fnv = 0;
  bool ok = pass(false, got);
  const bool matches = ok && (got == sum || (pass(true, got_fnv) && got_fnv == sum));
  std::fclose(f);
  if (!ok) return error = path + ": read failed", false;
  if (!matches)
    return error = path + ": checksum mismatch (corrupt file; rebuild it with `sketch2face db build`)", false;
  return true;
}

bool read_mesh_pack_entry(const std::string& path, int row, int expression, Eigen::MatrixXd& V,
                         std::string& error) {
  FILE* f = nullptr;
  FaceDatabase meta;
  if (!open_pack(path, f, meta, error)) return false;
  if (row < 0 || row >= meta.n_rows || expression < 0 || expression >= meta.n_expressions) {
    std::fclose(f);
    error = path + ": no mesh at row " + std::to_string(row) + ", expression " +
            std::to_string(expression);
    return false;
  }
  std::vector<float> buf(size_t(meta.n_coords));
  std::fseek(f, long(sizeof(PackHeader) + sizeof(float) * size_t((long(row) * meta.n_expressions + expression) * meta.n_coords)), SEEK_SET);
  const bool ok = std::fread(buf.data(), sizeof(float), buf.size(), f) == buf.size();
  std::fclose(f);
  if (!ok) {
    error = path + ": read failed";
    return false;
  }
  V.resize(meta.n_coords / 3, 3);
  for (long i = 0; i < V.rows(); ++i)
    for (int k = 0; k < 3; ++k) V(i, k) = buf[size_t(3 * i + k)];
  return true;
}

}  // namespace s2f::geom

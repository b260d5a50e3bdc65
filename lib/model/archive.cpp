#include "model/archive.h"

#include <array>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "util/error.h"
#include "util/safe_file.h"

namespace tclvm::model {

std::uint32_t crc32(const unsigned char* data, std::size_t n, std::uint32_t crc) {
  // The zlib polynomial, so Python's zlib.crc32 checks the same number.
  static const auto table = [] {
    std::array<std::uint32_t, 256> t{};
    for (std::uint32_t i = 0; i < 256; ++i) {
      std::uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      t[i] = c;
    }
    return t;
  }();
  crc = ~crc;
  for (std::size_t i = 0; i < n; ++i) crc = table[(crc ^ data[i]) & 0xFF] ^ (crc >> 8);
  return ~crc;
}

void Archive::put(const std::string& name, const Eigen::MatrixXd& m) {
  Record r{Type::Float64, m.rows(), m.cols(), {}, {}, {}};
  if (m.size() > 0) r.f.assign(m.data(), m.data() + m.size());
  records_[name] = std::move(r);
}
void Archive::put(const std::string& name, double v) { put(name, Eigen::MatrixXd::Constant(1, 1, v)); }
void Archive::put_ints(const std::string& name, const std::vector<std::int64_t>& v) {
  records_[name] = Record{Type::Int64, static_cast<std::int64_t>(v.size()), 1, {}, v, {}};
}
void Archive::put(const std::string& name, std::int64_t v) { put_ints(name, {v}); }
void Archive::put(const std::string& name, const std::string& s) {
  records_[name] = Record{Type::String, static_cast<std::int64_t>(s.size()), 1, {}, {}, s};
}

// With its article, for messages ("an int64 array", not "a int64 array").
static const char* type_name(Archive::Type t) {
  switch (t) {
    case Archive::Type::Float64: return "a float64 array";
    case Archive::Type::Int64: return "an int64 array";
    case Archive::Type::String: return "a string";
  }
  return "?";
}

const Archive::Record& Archive::get(const std::string& name, Type type) const {
  auto it = records_.find(name);
  if (it == records_.end()) throw Error(source_ + ": record '" + name + "' is missing");
  if (it->second.type != type)
    throw Error(source_ + ": record '" + name + "' is " + type_name(it->second.type) +
                ", expected " + type_name(type));
  return it->second;
}

Eigen::MatrixXd Archive::matrix(const std::string& name) const {
  const Record& r = get(name, Type::Float64);
  return Eigen::Map<const Eigen::MatrixXd>(r.f.data(), r.rows, r.cols);
}
Eigen::VectorXd Archive::vector(const std::string& name) const {
  const Record& r = get(name, Type::Float64);
  return Eigen::Map<const Eigen::VectorXd>(r.f.data(), r.rows * r.cols);
}
double Archive::scalar(const std::string& name) const {
  const Record& r = get(name, Type::Float64);
  if (r.f.size() != 1)
    throw Error(source_ + ": record '" + name + "' has " + std::to_string(r.f.size()) +
                " values, expected 1");
  return r.f[0];
}
std::vector<std::int64_t> Archive::ints(const std::string& name) const { return get(name, Type::Int64).i; }
std::int64_t Archive::integer(const std::string& name) const {
  const Record& r = get(name, Type::Int64);
  if (r.i.size() != 1)
    throw Error(source_ + ": record '" + name + "' has " + std::to_string(r.i.size()) +
                " values, expected 1");
  return r.i[0];
}
std::string Archive::string(const std::string& name) const { return get(name, Type::String).s; }

void Archive::put_lines(const std::string& name, const std::vector<std::string>& lines) {
  std::string joined;
  for (std::size_t k = 0; k < lines.size(); ++k) {
    if (lines[k].find('\n') != std::string::npos)
      throw Error("archive record '" + name + "': line " + std::to_string(k) + " holds a line break");
    joined += (k ? "\n" : "") + lines[k];
  }
  put(name, joined);
}

std::vector<std::string> Archive::lines(const std::string& name) const {
  const std::string& s = get(name, Type::String).s;
  std::vector<std::string> out;
  if (s.empty()) return out;
  for (std::size_t at = 0;;) {
    const std::size_t nl = s.find('\n', at);
    out.push_back(s.substr(at, nl == std::string::npos ? std::string::npos : nl - at));
    if (nl == std::string::npos) return out;
    at = nl + 1;
  }
}
std::vector<std::string> Archive::names() const {
  std::vector<std::string> n;
  for (const auto& [k, v] : records_) n.push_back(k);
  return n;
}
std::vector<std::string> Archive::names_with_prefix(const std::string& prefix) const {
  std::vector<std::string> n;
  for (const auto& [k, v] : records_)
    if (k.compare(0, prefix.size(), prefix) == 0) n.push_back(k);
  return n;
}

namespace {
template <class T>
void append(std::string& out, T v) {
  char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));  // little-endian hosts only (checked at load by the magic)
  out.append(b, sizeof(T));
}
struct Reader {
  const std::string& buf;
  std::size_t pos;
  const std::string& path;
  template <class T>
  T take(const char* what) {
    need(sizeof(T), what);
    T v;
    std::memcpy(&v, buf.data() + pos, sizeof(T));
    pos += sizeof(T);
    return v;
  }
  void need(std::size_t n, const char* what) {
    if (pos + n > buf.size() || pos + n < pos)
      throw Error(path + ": corrupt model file: " + what + " at byte " + std::to_string(pos) +
                  " runs past the end of the payload");
  }
};
constexpr std::size_t kHeaderBytes = 8 + 4 + 4 + 8 + 8;  // magic, version, crc, count, bytes
}  // namespace

void Archive::save(const std::string& path) const { write_file_atomically(path, bytes(), "model file"); }

std::string Archive::bytes() const {
  std::string payload;
  for (const auto& [name, r] : records_) {
    append<std::uint32_t>(payload, static_cast<std::uint32_t>(name.size()));
    payload += name;
    append<std::uint8_t>(payload, static_cast<std::uint8_t>(r.type));
    append<std::int64_t>(payload, r.rows);
    append<std::int64_t>(payload, r.cols);
    switch (r.type) {
      case Type::Float64:
        if (!r.f.empty()) payload.append(reinterpret_cast<const char*>(r.f.data()), r.f.size() * sizeof(double));
        break;
      case Type::Int64:
        if (!r.i.empty()) payload.append(reinterpret_cast<const char*>(r.i.data()), r.i.size() * sizeof(std::int64_t));
        break;
      case Type::String: payload += r.s; break;
    }
  }
  std::string header(kMagic, 8);
  append<std::uint32_t>(header, kFormatVersion);
  append<std::uint32_t>(header, crc32(reinterpret_cast<const unsigned char*>(payload.data()), payload.size()));
  append<std::uint64_t>(header, records_.size());
  append<std::uint64_t>(header, payload.size());
  header += payload;
  return header;
}

Archive Archive::load(const std::string& path) {
  {
    // A directory opens as a stream and fails inside libstdc++ without the file's name;
    // a FIFO or device would block or never end.
    std::error_code ec;
    const auto st = std::filesystem::status(path, ec);
    if (std::filesystem::is_directory(st)) throw Error(path + ": is a directory, expected a model file");
    if (std::filesystem::exists(st) && !std::filesystem::is_regular_file(st))
      throw Error(path + ": not a regular file, expected a model file");
  }
  std::ifstream f(path, std::ios::binary);
  if (!f) throw Error(path + ": cannot open model file");
  const std::string buf((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  if (f.bad()) throw Error(path + ": error while reading the model file");
  return parse(buf, path);
}

Archive Archive::parse(const std::string& buf, const std::string& path) {
  if (buf.size() < 8 || std::memcmp(buf.data(), kMagic, 8) != 0)
    throw Error(path + ": not a tclvm model file (the first 8 bytes are not 'TCLVMMDL')");
  if (buf.size() < kHeaderBytes)
    throw Error(path + ": truncated model file: " + std::to_string(buf.size()) +
                " bytes, shorter than the " + std::to_string(kHeaderBytes) + "-byte header");
  Reader h{buf, 8, path};
  const auto version = h.take<std::uint32_t>("version");
  const auto crc = h.take<std::uint32_t>("checksum");
  const auto count = h.take<std::uint64_t>("record count");
  const auto bytes = h.take<std::uint64_t>("payload size");
  if (version > kFormatVersion)
    throw Error(path + ": model format version " + std::to_string(version) +
                " is newer than this build reads (" + std::to_string(kFormatVersion) +
                "); update tclvm");
  if (version == 0) throw Error(path + ": corrupt model file: format version 0");
  if (buf.size() - kHeaderBytes < bytes)
    throw Error(path + ": truncated model file: header announces " + std::to_string(bytes) +
                " payload bytes, the file has " + std::to_string(buf.size() - kHeaderBytes));
  if (buf.size() - kHeaderBytes > bytes)
    throw Error(path + ": corrupt model file: " + std::to_string(buf.size() - kHeaderBytes - bytes) +
                " bytes after the announced payload");
  const std::uint32_t actual =
      crc32(reinterpret_cast<const unsigned char*>(buf.data()) + kHeaderBytes, bytes);
  if (actual != crc)
    throw Error(path + ": corrupt model file: checksum mismatch (stored " + std::to_string(crc) +
                ", computed " + std::to_string(actual) + ")");
  Archive a;
  a.source_ = path;
  Reader r{buf, kHeaderBytes, path};
  for (std::uint64_t k = 0; k < count; ++k) {
    const auto len = r.take<std::uint32_t>("record name length");
    r.need(len, "record name");
    std::string name = buf.substr(r.pos, len);
    r.pos += len;
    Record rec;
    const auto t = r.take<std::uint8_t>("record type");
    if (t < 1 || t > 3)
      throw Error(path + ": record '" + name + "' has unknown type " + std::to_string(t));
    rec.type = static_cast<Type>(t);
    rec.rows = r.take<std::int64_t>("rows");
    rec.cols = r.take<std::int64_t>("cols");
    if (rec.rows < 0 || rec.cols < 0 || (rec.cols != 0 && rec.rows > (std::int64_t(1) << 40) / std::max<std::int64_t>(rec.cols, 1)))
      throw Error(path + ": record '" + name + "' has an impossible shape " +
                  std::to_string(rec.rows) + "x" + std::to_string(rec.cols));
    const std::size_t n = static_cast<std::size_t>(rec.rows * rec.cols);
    switch (rec.type) {
      case Type::Float64:
        r.need(n * 8, "float64 data");
        rec.f.resize(n);
        if (n > 0) std::memcpy(rec.f.data(), buf.data() + r.pos, n * 8);  // data() may be null when empty
        r.pos += n * 8;
        break;
      case Type::Int64:
        r.need(n * 8, "int64 data");
        rec.i.resize(n);
        if (n > 0) std::memcpy(rec.i.data(), buf.data() + r.pos, n * 8);
        r.pos += n * 8;
        break;
      case Type::String:
        r.need(n, "string data");
        rec.s = buf.substr(r.pos, n);
        r.pos += n;
        break;
    }
    // A record named twice: which one the model gets would be the container's accident.
    if (!a.records_.emplace(name, std::move(rec)).second)
      throw Error(path + ": corrupt model file: record '" + name + "' appears twice");
  }
  if (r.pos != buf.size())
    throw Error(path + ": corrupt model file: " + std::to_string(buf.size() - r.pos) +
                " payload bytes after the last of " + std::to_string(count) + " records");
  return a;
}

}  // namespace tclvm::model

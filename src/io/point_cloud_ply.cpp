// PLY reader (ascii, binary_little_endian, binary_big_endian): the vertex element's x, y, z (and
// nx, ny, nz when present); every other property and element is skipped by its declared type.
#include <array>
#include <string>
#include <vector>

#include "io/point_cloud_parse.hpp"

namespace sphereguard::internal {

namespace {

enum class Encoding { kAscii, kLittle, kBig };

struct Property {
  std::string name;
  Scalar type = Scalar::kF32;  // the item type for lists
  bool list = false;
  Scalar count_type = Scalar::kU8;
};

struct Element {
  std::string name;
  std::uint64_t count = 0;
  std::size_t line = 0;
  std::vector<Property> properties;
  bool has_lists() const {
    for (const Property& p : properties)
      if (p.list) return true;
    return false;
  }
  std::size_t fixed_size() const {  // bytes of the non-list part (lists: their count field only)
    std::size_t n = 0;
    for (const Property& p : properties) n += scalar_size(p.list ? p.count_type : p.type);
    return n;
  }
};

struct PlyHeader {
  Encoding encoding = Encoding::kAscii;
  std::vector<Element> elements;
  std::size_t data_offset = 0;  // first byte after "end_header\n"
  std::size_t data_line = 0;    // line number of end_header
};

bool scalar_from_name(std::string_view name, Scalar& out) {
  static const std::array<std::pair<std::string_view, Scalar>, 16> kNames = {{
      {"char", Scalar::kI8},
      {"int8", Scalar::kI8},
      {"uchar", Scalar::kU8},
      {"uint8", Scalar::kU8},
      {"short", Scalar::kI16},
      {"int16", Scalar::kI16},
      {"ushort", Scalar::kU16},
      {"uint16", Scalar::kU16},
      {"int", Scalar::kI32},
      {"int32", Scalar::kI32},
      {"uint", Scalar::kU32},
      {"uint32", Scalar::kU32},
      {"float", Scalar::kF32},
      {"float32", Scalar::kF32},
      {"double", Scalar::kF64},
      {"float64", Scalar::kF64},
  }};
  for (const auto& [text, type] : kNames) {
    if (text == name) {
      out = type;
      return true;
    }
  }
  return false;
}

constexpr const char* kTypes =
    "char, uchar, short, ushort, int, uint, float, double (or int8 ... float64)";

PlyHeader read_header(std::string_view bytes, const std::string& source) {
  LineCursor cursor(bytes);
  TextLine line;
  std::vector<std::string_view> f;
  if (!cursor.next(line) || line.text != "ply") {
    fail_at_line(source, 1, "expected 'ply' (the PLY magic line)");
  }
  PlyHeader header;
  bool format_seen = false;
  while (true) {
    if (!cursor.next(line)) {
      fail_at_line(source, cursor.line(), "the header has no 'end_header' line (truncated file?)");
    }
    split_fields(line.text, f);
    if (f.empty()) fail_at_line(source, line.number, "empty header line");
    const std::string_view key = f[0];
    if (key == "comment" || key == "obj_info") continue;
    if (key == "format") {
      if (f.size() != 3) {
        fail_at_line(source, line.number, "expected 'format <encoding> 1.0'");
      }
      if (f[1] == "ascii") {
        header.encoding = Encoding::kAscii;
      } else if (f[1] == "binary_little_endian") {
        header.encoding = Encoding::kLittle;
      } else if (f[1] == "binary_big_endian") {
        header.encoding = Encoding::kBig;
      } else {
        fail_at_line(source, line.number,
                     "format: expected ascii, binary_little_endian or binary_big_endian, got '" +
                         std::string(f[1]) + "'");
      }
      if (f[2] != "1.0") {
        fail_at_line(source, line.number,
                     "format: expected version 1.0, got '" + std::string(f[2]) + "'");
      }
      format_seen = true;
    } else if (key == "element") {
      Element element;
      if (f.size() != 3) fail_at_line(source, line.number, "expected 'element <name> <count>'");
      element.name = std::string(f[1]);
      element.line = line.number;
      if (!parse_count(f[2], element.count)) {
        fail_at_line(source, line.number,
                     "element '" + element.name +
                         "': expected a non-negative integer count below 2^64, got '" +
                         std::string(f[2]) + "'");
      }
      header.elements.push_back(std::move(element));
    } else if (key == "property") {
      if (header.elements.empty()) {
        fail_at_line(source, line.number, "property before any 'element' line");
      }
      Property property;
      const bool list = f.size() >= 2 && f[1] == "list";
      if (list ? f.size() != 5 : f.size() != 3) {
        fail_at_line(source, line.number,
                     "expected 'property <type> <name>' or 'property list <count type> <item "
                     "type> <name>'");
      }
      property.list = list;
      property.name = std::string(f.back());
      const std::string_view type = list ? f[3] : f[1];
      if (!scalar_from_name(type, property.type) ||
          (list && !scalar_from_name(f[2], property.count_type))) {
        fail_at_line(
            source, line.number,
            "property '" + property.name + "': unknown type '" +
                std::string(list && !scalar_from_name(f[2], property.count_type) ? f[2] : type) +
                "'; expected one of " + kTypes);
      }
      if (list && (property.count_type == Scalar::kF32 || property.count_type == Scalar::kF64)) {
        fail_at_line(source, line.number,
                     "property '" + property.name + "': a list count must have an integer type");
      }
      Element& element = header.elements.back();
      for (const Property& other : element.properties) {
        if (other.name == property.name) {
          fail_at_line(
              source, line.number,
              "element '" + element.name + "': property '" + property.name + "' is declared twice");
        }
      }
      element.properties.push_back(std::move(property));
    } else if (key == "end_header") {
      if (f.size() != 1) fail_at_line(source, line.number, "expected 'end_header' alone");
      break;
    } else {
      fail_at_line(source, line.number,
                   "unknown header line '" + std::string(key) +
                       "'; expected format, element, property, comment, obj_info or end_header");
    }
  }
  if (!format_seen) fail_at_line(source, 2, "missing 'format' line");
  header.data_offset = cursor.offset();
  header.data_line = cursor.line();
  return header;
}

// Where the vertex element keeps x, y, z and the optional normal.
struct VertexLayout {
  std::size_t element = 0;
  std::array<int, 6> index{-1, -1, -1, -1, -1, -1};  // property index of x y z nx ny nz
  bool normals = false;
};

constexpr std::array<const char*, 6> kVertexNames = {"x", "y", "z", "nx", "ny", "nz"};

VertexLayout vertex_layout(const PlyHeader& header, const std::string& source) {
  VertexLayout layout;
  bool found = false;
  for (std::size_t e = 0; e < header.elements.size(); ++e) {
    if (header.elements[e].name == "vertex") {
      layout.element = e;
      found = true;
      break;
    }
  }
  if (!found) throw InputError(source + ": header: no 'element vertex' line (no points)");
  const Element& vertex = header.elements[layout.element];
  for (std::size_t p = 0; p < vertex.properties.size(); ++p) {
    for (int k = 0; k < 6; ++k) {
      if (vertex.properties[p].name == kVertexNames[k]) layout.index[k] = static_cast<int>(p);
    }
  }
  for (int k = 0; k < 6; ++k) {
    const int p = layout.index[k];
    if (p < 0) continue;
    const Property& property = vertex.properties[static_cast<std::size_t>(p)];
    if (property.list || (property.type != Scalar::kF32 && property.type != Scalar::kF64)) {
      fail_at_line(source, vertex.line,
                   "element vertex: property '" + property.name +
                       "': expected type float or double (a scalar, not a list)");
    }
  }
  for (int k = 0; k < 3; ++k) {
    if (layout.index[k] < 0) {
      fail_at_line(source, vertex.line,
                   std::string("element vertex: missing property '") + kVertexNames[k] + "'");
    }
  }
  const int normals = (layout.index[3] >= 0) + (layout.index[4] >= 0) + (layout.index[5] >= 0);
  if (normals != 0 && normals != 3) {
    fail_at_line(source, vertex.line, "element vertex: expected all of nx, ny, nz or none");
  }
  layout.normals = normals == 3;
  return layout;
}

std::string record_name(const Element& element, std::uint64_t i) {
  return element.name + " #" + std::to_string(i) + " of " + std::to_string(element.count);
}

// ---- binary ----

class BinaryReader {
 public:
  BinaryReader(std::string_view bytes, const PlyHeader& header, const VertexLayout& layout,
               const std::string& source)
      : bytes_(bytes),
        header_(header),
        layout_(layout),
        source_(source),
        big_(header.encoding == Encoding::kBig),
        pos_(header.data_offset) {}

  PointCloud read() {
    CloudBuilder cloud(layout_.normals, false);
    for (std::size_t e = 0; e < header_.elements.size(); ++e) {
      const Element& element = header_.elements[e];
      check_room(element);
      if (e == layout_.element) cloud.reserve(static_cast<std::size_t>(element.count));
      if (!element.has_lists()) {
        fixed(element, e == layout_.element ? &cloud : nullptr);
      } else {
        for (std::uint64_t i = 0; i < element.count; ++i) {
          record_with_lists(element, i, e == layout_.element ? &cloud : nullptr);
        }
      }
    }
    if (pos_ != bytes_.size()) {
      fail_at_byte(source_, pos_, "after the last element",
                   std::to_string(bytes_.size() - pos_) +
                       " bytes left over: the element counts do not match the data");
    }
    return cloud.finish(source_);
  }

 private:
  // Refuses counts the remaining bytes cannot hold, before anything is allocated.
  void check_room(const Element& element) const {
    const std::size_t size = element.fixed_size();
    const std::size_t left = bytes_.size() - pos_;
    if (size > 0 && element.count > left / size) {
      fail_at_byte(source_, pos_, "element '" + element.name + "'",
                   "the header declares " + std::to_string(element.count) + " records of " +
                       std::to_string(size) + (element.has_lists() ? "+" : "") +
                       " bytes but only " + std::to_string(left) +
                       " bytes follow (truncated file or wrong count)");
    }
  }

  void fixed(const Element& element, CloudBuilder* cloud) {
    const std::size_t size = element.fixed_size();
    if (!cloud) {
      pos_ += static_cast<std::size_t>(element.count) * size;
      return;
    }
    std::array<std::size_t, 6> offset{};
    std::size_t at = 0;
    for (std::size_t p = 0; p < element.properties.size(); ++p) {
      for (int k = 0; k < 6; ++k)
        if (layout_.index[k] == static_cast<int>(p)) offset[k] = at;
      at += scalar_size(element.properties[p].type);
    }
    std::array<Scalar, 6> type{};
    for (int k = 0; k < 6; ++k) {
      if (layout_.index[k] >= 0) type[k] = element.properties[layout_.index[k]].type;
    }
    const char* base = bytes_.data() + pos_;
    for (std::uint64_t i = 0; i < element.count; ++i) {
      const char* r = base + i * size;
      const double x = read_scalar(r + offset[0], type[0], big_);
      const double y = read_scalar(r + offset[1], type[1], big_);
      const double z = read_scalar(r + offset[2], type[2], big_);
      if (!cloud->add(x, y, z)) bad_value(element, i, pos_ + i * size, offset, {x, y, z}, 0);
      if (layout_.normals) {
        const double nx = read_scalar(r + offset[3], type[3], big_);
        const double ny = read_scalar(r + offset[4], type[4], big_);
        const double nz = read_scalar(r + offset[5], type[5], big_);
        if (!cloud->add_normal(nx, ny, nz))
          bad_value(element, i, pos_ + i * size, offset, {nx, ny, nz}, 3);
      }
    }
    pos_ += static_cast<std::size_t>(element.count) * size;
  }

  [[noreturn]] void bad_value(const Element& element, std::uint64_t i, std::size_t record,
                              const std::array<std::size_t, 6>& offset,
                              const std::array<double, 3>& v, int first) const {
    for (int k = 0; k < 3; ++k) {
      if (first == 0 ? !CloudBuilder::in_range(v[k]) : std::isinf(v[k])) {
        fail_at_byte(source_, record + offset[first + k],
                     record_name(element, i) + ", property '" + kVertexNames[first + k] + "'",
                     bad_coordinate(v[k], kVertexNames[first + k]));
      }
    }
    fail_at_byte(source_, record, record_name(element, i), "bad value");
  }

  const char* take(std::size_t n, const Element& element, std::uint64_t i, const Property& p) {
    if (bytes_.size() - pos_ < n) {
      fail_at_byte(source_, pos_, record_name(element, i) + ", property '" + p.name + "'",
                   "the file ends here (truncated file or wrong count)");
    }
    const char* at = bytes_.data() + pos_;
    pos_ += n;
    return at;
  }

  void record_with_lists(const Element& element, std::uint64_t i, CloudBuilder* cloud) {
    std::array<double, 6> v{};
    std::array<std::size_t, 6> offset{};
    const std::size_t record = pos_;
    for (std::size_t p = 0; p < element.properties.size(); ++p) {
      const Property& property = element.properties[p];
      if (property.list) {
        const double n = read_scalar(take(scalar_size(property.count_type), element, i, property),
                                     property.count_type, big_);
        if (n < 0) {
          fail_at_byte(source_, pos_ - scalar_size(property.count_type),
                       record_name(element, i) + ", property '" + property.name + "'",
                       "negative list count");
        }
        const std::size_t item = scalar_size(property.type);
        if (n > static_cast<double>((bytes_.size() - pos_) / item)) {
          fail_at_byte(source_, pos_,
                       record_name(element, i) + ", property '" + property.name + "'",
                       "list of " + std::to_string(static_cast<std::uint64_t>(n)) +
                           " items runs past the end of the file");
        }
        take(static_cast<std::size_t>(n) * item, element, i, property);
        continue;
      }
      const char* at = take(scalar_size(property.type), element, i, property);
      for (int k = 0; k < 6; ++k) {
        if (layout_.index[k] == static_cast<int>(p)) {
          v[k] = read_scalar(at, property.type, big_);
          offset[k] = static_cast<std::size_t>(at - bytes_.data()) - record;
        }
      }
    }
    if (!cloud) return;
    if (!cloud->add(v[0], v[1], v[2])) bad_value(element, i, record, offset, {v[0], v[1], v[2]}, 0);
    if (layout_.normals && !cloud->add_normal(v[3], v[4], v[5]))
      bad_value(element, i, record, offset, {v[3], v[4], v[5]}, 3);
  }

  std::string_view bytes_;
  const PlyHeader& header_;
  const VertexLayout& layout_;
  const std::string& source_;
  bool big_ = false;
  std::size_t pos_ = 0;
};

// ---- ascii ----

PointCloud read_ascii(std::string_view bytes, const PlyHeader& header, const VertexLayout& layout,
                      const std::string& source) {
  CloudBuilder cloud(layout.normals, false);
  LineCursor cursor(bytes, header.data_offset, header.data_line);
  TextLine line;
  std::vector<std::string_view> f;
  for (std::size_t e = 0; e < header.elements.size(); ++e) {
    const Element& element = header.elements[e];
    const bool vertex = e == layout.element;
    // Each record takes at least two bytes ("0\n"): never reserve more than the data can hold.
    if (vertex) {
      cloud.reserve(static_cast<std::size_t>(
          std::min<std::uint64_t>(element.count, (bytes.size() - cursor.offset()) / 2 + 1)));
    }
    for (std::uint64_t i = 0; i < element.count; ++i) {
      do {
        if (!cursor.next(line)) {
          fail_at_line(source, cursor.line(),
                       "the file ends after " + std::to_string(i) + " of " +
                           std::to_string(element.count) + " '" + element.name +
                           "' records (truncated file or wrong count)");
        }
        split_fields(line.text, f);
      } while (f.empty());
      std::array<double, 6> v{};
      std::size_t t = 0;
      auto number = [&](const std::string& what) {
        double value = 0.0;
        if (t >= f.size()) {
          fail_at_line(source, line.number,
                       record_name(element, i) + ": missing value for '" + what + "' (" +
                           std::to_string(f.size()) + " values on the line)");
        }
        if (!parse_double(f[t], value)) {
          fail_at_line(source, line.number,
                       record_name(element, i) + ", property '" + what +
                           "': expected a number, got '" + std::string(f[t]) + "'");
        }
        ++t;
        return value;
      };
      for (std::size_t p = 0; p < element.properties.size(); ++p) {
        const Property& property = element.properties[p];
        if (property.list) {
          const double n = number(property.name + " (list count)");
          if (!(n >= 0 && n == std::floor(n) && n <= static_cast<double>(f.size()))) {
            fail_at_line(source, line.number,
                         record_name(element, i) + ", property '" + property.name +
                             "': bad list count '" + std::string(f[t - 1]) + "'");
          }
          for (std::size_t k = 0; k < static_cast<std::size_t>(n); ++k) number(property.name);
          continue;
        }
        const double value = number(property.name);
        for (int k = 0; k < 6; ++k)
          if (layout.index[k] == static_cast<int>(p)) v[k] = value;
      }
      if (t != f.size()) {
        fail_at_line(source, line.number,
                     record_name(element, i) + ": " + std::to_string(f.size() - t) +
                         " extra values on the line (expected " + std::to_string(t) + ")");
      }
      if (!vertex) continue;
      auto bad = [&](int first) {
        for (int k = first; k < first + 3; ++k) {
          if (first == 0 ? !CloudBuilder::in_range(v[k]) : std::isinf(v[k])) {
            fail_at_line(source, line.number,
                         record_name(element, i) + ", property '" + kVertexNames[k] +
                             "': " + bad_coordinate(v[k], kVertexNames[k]));
          }
        }
      };
      if (!cloud.add(v[0], v[1], v[2])) bad(0);
      if (layout.normals && !cloud.add_normal(v[3], v[4], v[5])) bad(3);
    }
  }
  while (cursor.next(line)) {
    split_fields(line.text, f);
    if (!f.empty()) {
      fail_at_line(source, line.number,
                   "data after the last element: the element counts do not match the data");
    }
  }
  return cloud.finish(source);
}

}  // namespace

PointCloud parse_ply(std::string_view bytes, const std::string& source) {
  const PlyHeader header = read_header(bytes, source);
  const VertexLayout layout = vertex_layout(header, source);
  if (header.encoding == Encoding::kAscii) return read_ascii(bytes, header, layout, source);
  return BinaryReader(bytes, header, layout, source).read();
}

}  // namespace sphereguard::internal

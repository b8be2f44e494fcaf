#include "ctxmap/bag/cdr_dynamic.hpp"

#include <limits>

#include "ctxmap/bag/cdr_reader.hpp"

namespace ctxmap::bag {
namespace {

constexpr std::size_t kHuge = std::numeric_limits<std::size_t>::max() / 4;

std::size_t saturating_mul(std::size_t a, std::size_t b) {
  return b != 0 && a > kHuge / b ? kHuge : a * b;
}

class Decoder {
 public:
  Decoder(const MsgSchema& schema, std::span<const std::uint8_t> payload)
      : schema_(schema),
        reader_(payload, schema.root.empty() ? std::string_view("CDR payload")
                                             : std::string_view(schema.root)) {}

  nlohmann::json run(std::size_t* consumed) {
    nlohmann::json out = message(schema_.root_definition());
    if (consumed) *consumed = reader_.offset();
    return out;
  }

 private:
  nlohmann::json message(const MsgDefinition& def) {
    nlohmann::json out = nlohmann::json::object();
    // An empty message still carries one byte in CDR (rosidl's
    // structure_needs_at_least_one_member).
    if (def.fields.empty()) reader_.u8();
    for (const MsgField& f : def.fields) out[f.name] = field(f);
    return out;
  }

  nlohmann::json field(const MsgField& f) {
    reader_.field(f.name);
    if (f.array == ArrayKind::kNone) return element(f);
    std::size_t n = f.array_size;
    const std::size_t each = min_bytes(f);
    if (f.array == ArrayKind::kFixed) {
      if (saturating_mul(n, each) > reader_.remaining())
        reader_.fail("fixed array of " + std::to_string(n) + " elements exceeds the " +
                     std::to_string(reader_.remaining()) + " bytes left");
    } else {
      n = reader_.sequence_count(each);
      if (f.array == ArrayKind::kBounded && n > f.array_size)
        reader_.fail("sequence of " + std::to_string(n) + " elements exceeds its bound " +
                     std::to_string(f.array_size));
    }
    if (f.kind <= FieldKind::kFloat64) return primitive_array(f.kind, n);
    nlohmann::json out = nlohmann::json::array();
    for (std::size_t i = 0; i < n; ++i) {
      out.push_back(element(f));
      reader_.field(f.name);
    }
    return out;
  }

  template <class T>
  nlohmann::json bulk(std::size_t n) {
    std::vector<T> values(n);
    reader_.read_array(values.data(), n);
    return nlohmann::json(values);
  }

  nlohmann::json primitive_array(FieldKind kind, std::size_t n) {
    switch (kind) {
      case FieldKind::kBool: {
        std::vector<std::uint8_t> bytes(n);
        reader_.read_array(bytes.data(), n);
        nlohmann::json out = nlohmann::json::array();
        for (auto b : bytes) out.push_back(b != 0);
        return out;
      }
      case FieldKind::kInt8:
        return bulk<std::int8_t>(n);
      case FieldKind::kUint8:
        return bulk<std::uint8_t>(n);
      case FieldKind::kInt16:
        return bulk<std::int16_t>(n);
      case FieldKind::kUint16:
        return bulk<std::uint16_t>(n);
      case FieldKind::kInt32:
        return bulk<std::int32_t>(n);
      case FieldKind::kUint32:
        return bulk<std::uint32_t>(n);
      case FieldKind::kInt64:
        return bulk<std::int64_t>(n);
      case FieldKind::kUint64:
        return bulk<std::uint64_t>(n);
      case FieldKind::kFloat32:
        return bulk<float>(n);
      default:
        return bulk<double>(n);
    }
  }

  nlohmann::json element(const MsgField& f) {
    cdr::Reader& r = reader_;
    switch (f.kind) {
      case FieldKind::kBool:
        return r.boolean();
      case FieldKind::kInt8:
        return r.read<std::int8_t>();
      case FieldKind::kUint8:
        return r.read<std::uint8_t>();
      case FieldKind::kInt16:
        return r.read<std::int16_t>();
      case FieldKind::kUint16:
        return r.read<std::uint16_t>();
      case FieldKind::kInt32:
        return r.read<std::int32_t>();
      case FieldKind::kUint32:
        return r.read<std::uint32_t>();
      case FieldKind::kInt64:
        return r.read<std::int64_t>();
      case FieldKind::kUint64:
        return r.read<std::uint64_t>();
      case FieldKind::kFloat32:
        return r.read<float>();
      case FieldKind::kFloat64:
        return r.read<double>();
      case FieldKind::kString:
        return r.string();
      case FieldKind::kWString:
        r.fail("wstring fields are not supported");
      case FieldKind::kTime: {
        const std::uint32_t sec = r.u32();
        return {{"sec", sec}, {"nsec", r.u32()}};
      }
      case FieldKind::kDuration: {
        const std::int32_t sec = r.i32();
        return {{"sec", sec}, {"nsec", r.i32()}};
      }
      case FieldKind::kMessage:
        break;
    }
    return message(schema_.types.at(f.type));
  }

  // The fewest bytes one element of f can take, to check counts before decoding them.
  std::size_t min_bytes(const MsgField& f) {
    switch (f.kind) {
      case FieldKind::kBool:
      case FieldKind::kInt8:
      case FieldKind::kUint8:
        return 1;
      case FieldKind::kInt16:
      case FieldKind::kUint16:
        return 2;
      case FieldKind::kInt32:
      case FieldKind::kUint32:
      case FieldKind::kFloat32:
      case FieldKind::kString:
      case FieldKind::kWString:
        return 4;
      case FieldKind::kInt64:
      case FieldKind::kUint64:
      case FieldKind::kFloat64:
      case FieldKind::kTime:
      case FieldKind::kDuration:
        return 8;
      case FieldKind::kMessage:
        break;
    }
    return message_min_bytes(f.type);
  }

  std::size_t message_min_bytes(const std::string& type) {
    if (const auto it = min_sizes_.find(type); it != min_sizes_.end()) return it->second;
    const MsgDefinition& def = schema_.types.at(type);
    std::size_t total = def.fields.empty() ? 1 : 0;
    for (const MsgField& f : def.fields) {
      const std::size_t one = min_bytes(f);
      if (f.array == ArrayKind::kNone)
        total += one;
      else if (f.array == ArrayKind::kFixed)
        total += saturating_mul(one, f.array_size);
      else
        total += 4;
      total = std::min(total, kHuge);
    }
    min_sizes_[type] = total;
    return total;
  }

  const MsgSchema& schema_;
  cdr::Reader reader_;
  std::map<std::string, std::size_t> min_sizes_;
};

}  // namespace

nlohmann::json decode_cdr(const MsgSchema& schema, std::span<const std::uint8_t> payload,
                          std::size_t* consumed) {
  return Decoder(schema, payload).run(consumed);
}

}  // namespace ctxmap::bag

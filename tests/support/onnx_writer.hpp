#pragma once
// A minimal writer of the ONNX file format (an onnx.ModelProto in protobuf wire format), so tests
// can build small models with exact input/output contracts without the protobuf library or any
// downloaded weights. Only what the tests need is covered: one graph of nodes in the default
// domain, float/int64 initializers, tensor-typed graph inputs and outputs with fixed or symbolic
// dims. Field numbers follow onnx/onnx.proto (checked with onnx.checker and onnx.load).
//
// Usage:
//   onnx::Model m;
//   m.add_input("x", onnx::ElemType::kFloat, {"batch", 3});
//   m.add_initializer(onnx::float_tensor("two", {}, {2.0f}));
//   m.add_node("Mul", {"x", "two"}, {"y"});
//   m.add_output("y", onnx::ElemType::kFloat, {"batch", 3});
//   m.save(dir / "double.onnx");

#include <concepts>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace ctxmap::test::onnx {

// Protobuf wire format: every field is a varint tag (field number << 3 | wire type) followed by a
// varint, 4 little-endian bytes, or a varint length and that many bytes.
namespace pb {

enum class WireType : std::uint32_t { kVarint = 0, kLengthDelimited = 2, kFixed32 = 5 };

inline void put_varint(std::string& out, std::uint64_t v) {
  while (v >= 0x80) {
    out.push_back(static_cast<char>((v & 0x7f) | 0x80));
    v >>= 7;
  }
  out.push_back(static_cast<char>(v));
}

inline void put_tag(std::string& out, std::uint32_t field, WireType type) {
  put_varint(out, (std::uint64_t{field} << 3) | static_cast<std::uint32_t>(type));
}

// int32 and int64 fields alike: negative values are sign-extended to 64 bits (10 bytes), as
// protobuf encodes them.
inline void put_int(std::string& out, std::uint32_t field, std::int64_t v) {
  put_tag(out, field, WireType::kVarint);
  put_varint(out, static_cast<std::uint64_t>(v));
}

// Byte by byte rather than memcpy of the whole value, so the output is little-endian on any host.
inline void put_float_bits(std::string& out, float v) {
  std::uint32_t bits = 0;
  std::memcpy(&bits, &v, sizeof bits);
  for (int k = 0; k < 4; ++k) out.push_back(static_cast<char>((bits >> (8 * k)) & 0xff));
}

inline void put_int64_bits(std::string& out, std::int64_t v) {
  const auto bits = static_cast<std::uint64_t>(v);
  for (int k = 0; k < 8; ++k) out.push_back(static_cast<char>((bits >> (8 * k)) & 0xff));
}

inline void put_float(std::string& out, std::uint32_t field, float v) {
  put_tag(out, field, WireType::kFixed32);
  put_float_bits(out, v);
}

// Strings, bytes and embedded messages share one encoding.
inline void put_bytes(std::string& out, std::uint32_t field, std::string_view bytes) {
  put_tag(out, field, WireType::kLengthDelimited);
  put_varint(out, bytes.size());
  out.append(bytes);
}

// Packed repeated scalars (one length-delimited field). Parsers accept the packed form for every
// repeated scalar field, also those onnx.proto does not mark [packed = true].
inline void put_packed_ints(std::string& out, std::uint32_t field,
                            const std::vector<std::int64_t>& values) {
  if (values.empty()) return;
  std::string body;
  for (std::int64_t v : values) put_varint(body, static_cast<std::uint64_t>(v));
  put_bytes(out, field, body);
}

inline void put_packed_floats(std::string& out, std::uint32_t field,
                              const std::vector<float>& values) {
  if (values.empty()) return;
  std::string body;
  body.reserve(4 * values.size());
  for (float v : values) put_float_bits(body, v);
  put_bytes(out, field, body);
}

}  // namespace pb

// TensorProto.DataType values.
enum class ElemType : std::int32_t { kFloat = 1, kInt32 = 6, kInt64 = 7, kBool = 9 };

// AttributeProto.AttributeType values.
enum class AttrType : std::int32_t {
  kFloat = 1,
  kInt = 2,
  kString = 3,
  kTensor = 4,
  kFloats = 6,
  kInts = 7
};

// A constant tensor (initializer or tensor attribute). Only FLOAT and INT64 hold data here.
struct Tensor {
  std::string name;
  ElemType type = ElemType::kFloat;
  std::vector<std::int64_t> dims;        // empty: a scalar
  std::vector<float> float_data;         // type kFloat
  std::vector<std::int64_t> int64_data;  // type kInt64
  bool raw = true;  // raw_data (little-endian bytes, ONNX's usual form) or float_data/int64_data

  std::string serialize() const {
    std::int64_t count = 1;
    for (std::int64_t d : dims) count *= d;
    const std::size_t held = type == ElemType::kFloat ? float_data.size() : int64_data.size();
    if (type != ElemType::kFloat && type != ElemType::kInt64)
      throw std::invalid_argument("onnx::Tensor '" + name + "': only FLOAT and INT64 hold data");
    if (static_cast<std::int64_t>(held) != count)
      throw std::invalid_argument("onnx::Tensor '" + name + "': " + std::to_string(held) +
                                  " values for " + std::to_string(count) + " elements");
    std::string out;
    // dims: repeated int64 without [packed = true] in onnx.proto; written unpacked like protobuf.
    for (std::int64_t d : dims) pb::put_int(out, 1, d);
    pb::put_int(out, 2, static_cast<std::int32_t>(type));
    if (!name.empty()) pb::put_bytes(out, 8, name);
    if (raw) {
      std::string bytes;
      if (type == ElemType::kFloat) {
        for (float v : float_data) pb::put_float_bits(bytes, v);
      } else {
        for (std::int64_t v : int64_data) pb::put_int64_bits(bytes, v);
      }
      pb::put_bytes(out, 9, bytes);
    } else if (type == ElemType::kFloat) {
      pb::put_packed_floats(out, 4, float_data);
    } else {
      pb::put_packed_ints(out, 7, int64_data);
    }
    return out;
  }
};

inline Tensor float_tensor(std::string name, std::vector<std::int64_t> dims,
                           std::vector<float> values, bool raw = true) {
  Tensor t;
  t.name = std::move(name);
  t.type = ElemType::kFloat;
  t.dims = std::move(dims);
  t.float_data = std::move(values);
  t.raw = raw;
  return t;
}

inline Tensor int64_tensor(std::string name, std::vector<std::int64_t> dims,
                           std::vector<std::int64_t> values, bool raw = true) {
  Tensor t;
  t.name = std::move(name);
  t.type = ElemType::kInt64;
  t.dims = std::move(dims);
  t.int64_data = std::move(values);
  t.raw = raw;
  return t;
}

struct Attribute {
  std::string name;
  AttrType type = AttrType::kInt;
  float f = 0.0f;
  std::int64_t i = 0;
  std::string s;
  Tensor t;
  std::vector<float> floats;
  std::vector<std::int64_t> ints;

  std::string serialize() const {
    std::string out;
    pb::put_bytes(out, 1, name);
    switch (type) {
      case AttrType::kFloat:
        pb::put_float(out, 2, f);
        break;
      case AttrType::kInt:
        pb::put_int(out, 3, i);
        break;
      case AttrType::kString:
        pb::put_bytes(out, 4, s);
        break;
      case AttrType::kTensor:
        pb::put_bytes(out, 5, t.serialize());
        break;
      case AttrType::kFloats:
        pb::put_packed_floats(out, 7, floats);
        break;
      case AttrType::kInts:
        pb::put_packed_ints(out, 8, ints);
        break;
    }
    pb::put_int(out, 20, static_cast<std::int32_t>(type));
    return out;
  }
};

inline Attribute attr_int(std::string name, std::int64_t v) {
  Attribute a;
  a.name = std::move(name);
  a.type = AttrType::kInt;
  a.i = v;
  return a;
}

inline Attribute attr_float(std::string name, float v) {
  Attribute a;
  a.name = std::move(name);
  a.type = AttrType::kFloat;
  a.f = v;
  return a;
}

inline Attribute attr_string(std::string name, std::string v) {
  Attribute a;
  a.name = std::move(name);
  a.type = AttrType::kString;
  a.s = std::move(v);
  return a;
}

inline Attribute attr_ints(std::string name, std::vector<std::int64_t> v) {
  Attribute a;
  a.name = std::move(name);
  a.type = AttrType::kInts;
  a.ints = std::move(v);
  return a;
}

inline Attribute attr_floats(std::string name, std::vector<float> v) {
  Attribute a;
  a.name = std::move(name);
  a.type = AttrType::kFloats;
  a.floats = std::move(v);
  return a;
}

inline Attribute attr_tensor(std::string name, Tensor v) {
  Attribute a;
  a.name = std::move(name);
  a.type = AttrType::kTensor;
  a.t = std::move(v);
  return a;
}

struct Node {
  std::string op_type;
  std::vector<std::string> inputs;  // "" for an omitted optional input
  std::vector<std::string> outputs;
  std::string name;
  std::string domain;  // "": the default ONNX operator set
  std::vector<Attribute> attributes;

  std::string serialize() const {
    std::string out;
    for (const auto& in : inputs) pb::put_bytes(out, 1, in);
    for (const auto& o : outputs) pb::put_bytes(out, 2, o);
    if (!name.empty()) pb::put_bytes(out, 3, name);
    pb::put_bytes(out, 4, op_type);
    for (const auto& a : attributes) pb::put_bytes(out, 5, a.serialize());
    pb::put_bytes(out, 7, domain);
    return out;
  }
};

// One dimension of a declared shape: a fixed size (dim_value) or a symbol (dim_param). Implicit,
// so shapes read like {1, "num_points", 2}; the integral template keeps a literal 0 from being
// taken for a null const char*.
struct Dim {
  std::int64_t value = -1;
  std::string param;  // non-empty: symbolic

  Dim(std::integral auto v)
      : value(static_cast<std::int64_t>(v)) {}  // NOLINT(google-explicit-constructor)
  Dim(std::string p) : param(std::move(p)) {}   // NOLINT(google-explicit-constructor)
  Dim(const char* p) : param(p) {}              // NOLINT(google-explicit-constructor)

  bool symbolic() const { return !param.empty(); }
};

// A graph input or output: a tensor of elem_type with the given shape.
struct ValueInfo {
  std::string name;
  ElemType elem_type = ElemType::kFloat;
  std::vector<Dim> shape;

  std::string serialize() const {
    std::string shape_msg;
    for (const Dim& d : shape) {
      std::string dim_msg;
      if (d.symbolic()) {
        pb::put_bytes(dim_msg, 2, d.param);
      } else {
        pb::put_int(dim_msg, 1, d.value);
      }
      pb::put_bytes(shape_msg, 1, dim_msg);
    }
    std::string tensor_msg;
    pb::put_int(tensor_msg, 1, static_cast<std::int32_t>(elem_type));
    // Written also for a rank-0 shape: an absent shape would mean "rank unknown".
    pb::put_bytes(tensor_msg, 2, shape_msg);
    std::string type_msg;
    pb::put_bytes(type_msg, 1, tensor_msg);
    std::string out;
    pb::put_bytes(out, 1, name);
    pb::put_bytes(out, 2, type_msg);
    return out;
  }
};

// A ModelProto with one graph. Nodes must be added in topological order (ONNX requires it).
struct Model {
  std::string graph_name = "ctxmap_test_graph";
  std::vector<Node> nodes;
  std::vector<Tensor> initializers;
  std::vector<ValueInfo> inputs;
  std::vector<ValueInfo> outputs;
  std::int64_t ir_version = 8;  // IR of ONNX 1.10+, which ONNX Runtime 1.10+ reads
  std::int64_t opset_version = 17;
  std::string producer_name = "ctxmap-tests";

  // name empty: "<op_type>_<index>", so runtime messages can point at the node.
  Node& add_node(std::string op_type, std::vector<std::string> node_inputs,
                 std::vector<std::string> node_outputs, std::vector<Attribute> attributes = {},
                 std::string name = {}) {
    Node n;
    if (name.empty()) name = op_type + "_" + std::to_string(nodes.size());
    n.op_type = std::move(op_type);
    n.inputs = std::move(node_inputs);
    n.outputs = std::move(node_outputs);
    n.name = std::move(name);
    n.attributes = std::move(attributes);
    nodes.push_back(std::move(n));
    return nodes.back();
  }

  void add_initializer(Tensor t) { initializers.push_back(std::move(t)); }

  void add_input(std::string name, ElemType type, std::vector<Dim> shape) {
    inputs.push_back({std::move(name), type, std::move(shape)});
  }

  void add_output(std::string name, ElemType type, std::vector<Dim> shape) {
    outputs.push_back({std::move(name), type, std::move(shape)});
  }

  // Renames a value everywhere: graph inputs/outputs, node inputs/outputs, initializers.
  void rename_value(const std::string& from, const std::string& to) {
    auto swap = [&](std::string& s) {
      if (s == from) s = to;
    };
    for (auto& v : inputs) swap(v.name);
    for (auto& v : outputs) swap(v.name);
    for (auto& t : initializers) swap(t.name);
    for (auto& n : nodes) {
      for (auto& s : n.inputs) swap(s);
      for (auto& s : n.outputs) swap(s);
    }
  }

  std::string serialize() const {
    std::string graph;
    for (const auto& n : nodes) pb::put_bytes(graph, 1, n.serialize());
    pb::put_bytes(graph, 2, graph_name);
    for (const auto& t : initializers) pb::put_bytes(graph, 5, t.serialize());
    for (const auto& v : inputs) pb::put_bytes(graph, 11, v.serialize());
    for (const auto& v : outputs) pb::put_bytes(graph, 12, v.serialize());

    std::string opset;
    pb::put_bytes(opset, 1, "");
    pb::put_int(opset, 2, opset_version);

    std::string out;
    pb::put_int(out, 1, ir_version);
    pb::put_bytes(out, 2, producer_name);
    pb::put_bytes(out, 7, graph);
    pb::put_bytes(out, 8, opset);
    return out;
  }

  void save(const std::filesystem::path& path) const {
    const std::string bytes = serialize();
    std::ofstream f(path, std::ios::binary | std::ios::trunc);
    if (!f) throw std::runtime_error("onnx::Model::save: cannot open " + path.string());
    f.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    if (!f) throw std::runtime_error("onnx::Model::save: cannot write " + path.string());
  }
};

}  // namespace ctxmap::test::onnx

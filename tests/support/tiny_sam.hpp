#pragma once
// Tiny stand-ins for the SAM 1 and SAM 2 ONNX models: the real input/output contracts (names,
// element types, fixed and symbolic dims), but closed-form outputs, so the segmenter can be
// tested end to end through ONNX Runtime without downloading any weights. Every model is a few
// cheap ONNX ops (opset 17, IR 8); a SAM 1 decode at 480 x 640 takes about 1 ms on one core.
//
// Tests compute expected values from the closed forms below. The models compute them in float32
// in the order written: the same float32 expressions in C++ match exactly; computed in double,
// compare with a tolerance (1e-4 relative is ample).
//
// Coordinates: x is the column, y the row; pixel (x, y) is the integer index (no +0.5 centre).
//
// Wrong-contract models, for tests of the segmenter's checks (all load and run in ONNX Runtime):
//   write_tiny_sam_decoder(p, {}, {.rename = {{"point_coords", "coords"}}});
//   write_tiny_sam_decoder(p, {}, {.retype_inputs = {{"orig_im_size", onnx::ElemType::kInt64}}});
//   write_tiny_sam_encoder(p, {.embedding_channels = 128});  // output [1, 128, 64, 64]

#include <array>
#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "onnx_writer.hpp"

namespace ctxmap::test {

// Changes to a model's contract, for tests of how the segmenter rejects the wrong model. Names
// refer to the model's normal contract; retyping is applied before renaming. The {} initializers
// keep designated initializers ({.rename = ...}) free of -Wmissing-field-initializers.
struct ContractTweak {
  // Graph inputs or outputs to give another name, e.g. {{"point_coords", "coords"}}.
  std::vector<std::pair<std::string, std::string>> rename{};
  // Graph inputs to declare with another element type, e.g. {{"orig_im_size",
  // onnx::ElemType::kInt64}}. The graph casts such an input back to its normal type first, so the
  // model still loads and runs (fed the declared type) and gives the same closed-form outputs.
  std::vector<std::pair<std::string, onnx::ElemType>> retype_inputs{};
};

// ---------------------------------------------------------------------------------------------
// SAM 1 (ViT-B/L/H or MobileSAM, encoder and the official decoder export)
// ---------------------------------------------------------------------------------------------

// Encoder: input <input_name> FLOAT [1, 3, S, S] (S = input_size), output <output_name> FLOAT
// [1, C, S/16, S/16] (C = embedding_channels):
//   embedding[0, c, i, j] = mean of input[0, c % 3, 16i .. 16i+15, 16j .. 16j+15]
// (AveragePool 16x16 stride 16, then a 1x1 Conv whose weight copies input channel c % 3).
// The defaults are the real contract; change them for a wrong-contract model (e.g.
// embedding_channels = 128 gives output [1, 128, 64, 64]).
struct TinySamEncoderOptions {
  std::string input_name = "images";
  std::string output_name = "image_embeddings";
  std::int64_t input_size = 1024;  // S; a multiple of 16
  std::int64_t embedding_channels = 256;
};

// Decoder, the official segment-anything ONNX export (scripts/export_onnx_model.py):
//   inputs  image_embeddings FLOAT [1, 256, 64, 64]
//           point_coords     FLOAT [B, "num_points", 2]  (x, y in the 1024-frame)
//           point_labels     FLOAT [B, "num_points"]
//           mask_input       FLOAT [B, 1, 256, 256]
//           has_mask_input   FLOAT [B]
//           orig_im_size     FLOAT [2]                   ([H, W] of the original image)
//   outputs masks            FLOAT [B, M, "mask_height", "mask_width"]  (logits)
//           iou_predictions  FLOAT [B, M]
//           low_res_masks    FLOAT [B, M, 256, 256]
// B = 1 (the official export) or "batch" when dynamic_batch. M = 4 when multimask_outputs (mask 0
// is SAM's single-mask output, masks 1..3 its three multimask outputs), else M = 1 (the
// --return-single-mask export), which uses index 0 of each parameter array.
//
// Closed form, per batch entry b (all in float32):
//   valid_n   = point_labels[b, n] >= 0   (label -1 marks padding points, which are ignored
//                                          whatever their coordinates; labels 0 and 1 (points)
//                                          and 2 and 3 (box corners) all count alike)
//   (cx, cy)  = sum over valid n of point_coords[b, n] / max(number of valid points, 1)
//               — the mean of the valid points, so a box's centre; (0, 0) if none is valid.
//   s         = max(orig_im_size[0], orig_im_size[1]) / 1024
//   H, W      = int64(orig_im_size[0]), int64(orig_im_size[1])   (truncated)
//   d2(x, y)  = (x - cx*s)^2 + (y - cy*s)^2,   x in [0, W), y in [0, H)
//   masks[b, k, y, x]     = (radius[k] * radius[k] - d2(x, y)) / softness[k]
//   iou_predictions[b, k] = iou_base[k] - (cy * iou_slope) / 1024   (cy in the 1024-frame)
//   low_res_masks         = 0
// So mask k is a disc of radius radius[k] output pixels (logit > 0 where d2 < radius[k]^2) around
// the prompt centre mapped to the original image. image_embeddings, mask_input and
// has_mask_input do not change any output (whatever their values, NaN included: each adds
// exactly 0 to iou_predictions; a mask prompt has no effect), but the graph reads them, so ONNX
// Runtime refuses a run that leaves one out, as it does with the real model (the error names the
// first node that reads it: "... Missing Input: has_mask_input"). Their sizes are checked only
// against the declared shapes.
struct TinySamDecoderParams {
  std::array<float, 4> radius{30.0f, 20.0f, 30.0f, 40.0f};  // output pixels
  std::array<float, 4> softness{10.0f, 10.0f, 10.0f, 10.0f};
  // Distinct, so SAM's "best of the multimask outputs" is unambiguous: mask 3 (radius 40).
  std::array<float, 4> iou_base{0.90f, 0.80f, 0.85f, 0.95f};
  float iou_slope = 0.0f;
  bool multimask_outputs = true;  // M = 4, else M = 1
  bool dynamic_batch = false;     // B = "batch", else 1
};

// ---------------------------------------------------------------------------------------------
// SAM 2 (SAM 2 / 2.1 as split by samexporter's export_sam2.py)
// ---------------------------------------------------------------------------------------------

// Encoder: input "image" FLOAT [1, 3, 1024, 1024]; outputs, in this order,
//   high_res_feats_0 FLOAT [1, 32, 256, 256]   = mean over 4x4 patches of input channel c % 3
//   high_res_feats_1 FLOAT [1, 64, 128, 128]   = mean over 8x8 patches of input channel c % 3
//   image_embed      FLOAT [1, 256, 64, 64]    = mean over 16x16 patches of input channel c % 3
// i.e. out[0, c, i, j] = mean of input[0, c % 3, k*i .. k*i+k-1, k*j .. k*j+k-1] for k = 4, 8, 16.

// Decoder:
//   inputs  image_embed      FLOAT [1, 256, 64, 64]
//           high_res_feats_0 FLOAT [1, 32, 256, 256]
//           high_res_feats_1 FLOAT [1, 64, 128, 128]
//           point_coords     FLOAT ["num_labels", "num_points", 2]  (x, y in the 1024-frame)
//           point_labels     FLOAT ["num_labels", "num_points"]
//           mask_input       FLOAT ["num_labels", 1, 256, 256]
//           has_mask_input   FLOAT ["num_labels"]
//   outputs masks            FLOAT ["num_labels", 3, 256, 256]  (low-res logits of the 1024 x 1024
//                                                               frame: one per 4x4 input pixels)
//           iou_predictions  FLOAT ["num_labels", 3]
// Closed form, per batch entry b (float32):
//   (cx, cy)  = mean of the valid points, exactly as for SAM 1 (labels >= 0; (0, 0) if none)
//   d2(x, y)  = (x - cx/4)^2 + (y - cy/4)^2,   x, y in [0, 256)  (low-res pixels)
//   masks[b, k, y, x]     = clamp((radius[k] * radius[k] - d2(x, y)) / softness[k], -32, 32)
//   iou_predictions[b, k] = iou_base[k] - (cy * iou_slope) / 1024   (cy in the 1024-frame)
// The clamp is the exporter's (it clamps masks to [-32, 32]). image_embed, high_res_feats_*,
// mask_input and has_mask_input do not change any output but must be fed, as for SAM 1.
struct TinySam2DecoderParams {
  std::array<float, 3> radius{5.0f, 7.5f, 10.0f};  // low-res pixels (x4 in the 1024-frame)
  std::array<float, 3> softness{2.0f, 2.0f, 2.0f};
  // Distinct, so the best mask is unambiguous: mask 1 (radius 7.5, 30 px in the 1024-frame).
  std::array<float, 3> iou_base{0.80f, 0.95f, 0.90f};
  float iou_slope = 0.0f;
};

// ---------------------------------------------------------------------------------------------
// Implementation
// ---------------------------------------------------------------------------------------------

namespace tiny_sam_detail {

constexpr std::int64_t kFloat = static_cast<std::int64_t>(onnx::ElemType::kFloat);
constexpr std::int64_t kInt64 = static_cast<std::int64_t>(onnx::ElemType::kInt64);
constexpr std::int64_t kBool = static_cast<std::int64_t>(onnx::ElemType::kBool);

// Adds single-output nodes and constant initializers under generated names, so the graphs below
// read like the formulas they compute.
class Builder {
 public:
  explicit Builder(onnx::Model& m) : m_(m) {}

  std::string op(std::string op_type, std::vector<std::string> inputs,
                 std::vector<onnx::Attribute> attributes = {}, std::string output = {}) {
    if (output.empty()) output = "t" + std::to_string(counter_++) + "_" + op_type;
    m_.add_node(std::move(op_type), std::move(inputs), {output}, std::move(attributes));
    return output;
  }

  std::string f32(std::vector<std::int64_t> dims, std::vector<float> values) {
    std::string name = "c" + std::to_string(counter_++);
    m_.add_initializer(onnx::float_tensor(name, std::move(dims), std::move(values)));
    return name;
  }

  std::string i64(std::vector<std::int64_t> dims, std::vector<std::int64_t> values) {
    std::string name = "c" + std::to_string(counter_++);
    m_.add_initializer(onnx::int64_tensor(name, std::move(dims), std::move(values)));
    return name;
  }

  std::string scalar(float v) { return f32({}, {v}); }

  // Opset 13+: Unsqueeze and ReduceSum take their axes as an input.
  std::string unsqueeze(const std::string& x, std::vector<std::int64_t> axes) {
    const auto n = static_cast<std::int64_t>(axes.size());
    return op("Unsqueeze", {x, i64({n}, std::move(axes))});
  }

  std::string reduce_sum(const std::string& x, std::int64_t axis, bool keepdims) {
    return op("ReduceSum", {x, i64({1}, {axis})}, {onnx::attr_int("keepdims", keepdims ? 1 : 0)});
  }

  std::string cast(const std::string& x, std::int64_t to) {
    return op("Cast", {x}, {onnx::attr_int("to", to)});
  }

  // x[:, index] of a rank-2 tensor, as rank 1.
  std::string column(const std::string& x, std::int64_t index) {
    return op("Gather", {x, i64({}, {index})}, {onnx::attr_int("axis", 1)});
  }

  std::string square(const std::string& x) { return op("Mul", {x, x}); }

  // A scalar 0 that depends on input x, so ONNX Runtime requires x fed although no output needs
  // its values: x's first element, cast to BOOL and back (0 or 1 even for NaN or inf), times 0.
  // One element, not a reduction, so a decode does not pay for reading a whole 1M-element
  // embedding.
  std::string zero_from(const std::string& x, std::int64_t rank) {
    const std::vector<std::int64_t> starts(static_cast<std::size_t>(rank), 0);
    const std::vector<std::int64_t> ends(static_cast<std::size_t>(rank), 1);
    const auto first = op("Slice", {x, i64({rank}, starts), i64({rank}, ends)});  // [1, ..., 1]
    const auto flag = cast(cast(first, kBool), kFloat);
    // ReduceSum with no axes: a scalar also when x is empty (a batch of 0 prompts).
    return op("ReduceSum", {op("Mul", {flag, scalar(0.0f)})}, {onnx::attr_int("keepdims", 0)});
  }

  // The sum of zero_from over several inputs.
  std::string zero_from(const std::vector<std::pair<std::string, std::int64_t>>& inputs) {
    std::string sum;
    for (const auto& [name, rank] : inputs) {
      const auto z = zero_from(name, rank);
      sum = sum.empty() ? z : op("Add", {sum, z});
    }
    return sum;
  }

 private:
  onnx::Model& m_;
  int counter_ = 0;
};

inline onnx::Model new_model(std::string graph_name) {
  onnx::Model m;
  m.graph_name = std::move(graph_name);
  return m;
}

// [B, 2]: mean of coords [B, N, 2] over the points whose label [B, N] is >= 0; (0, 0) if none.
inline std::string prompt_centre(Builder& b, const std::string& coords, const std::string& labels) {
  const auto valid = b.op("GreaterOrEqual", {labels, b.scalar(0.0f)});  // [B, N] bool
  const auto count = b.reduce_sum(b.cast(valid, kFloat), 1, true);      // [B, 1]
  const auto denom = b.op("Max", {count, b.scalar(1.0f)});
  // Where, not a multiply by 0/1, so whatever a padding point holds cannot leak in as NaN.
  const auto kept = b.op("Where", {b.unsqueeze(valid, {2}), coords, b.scalar(0.0f)});  // [B,N,2]
  return b.op("Div", {b.reduce_sum(kept, 1, false), denom});                           // [B, 2]
}

// out = 1x1 Conv(AveragePool_k(image)) with weight [channels, 3, 1, 1] copying channel c % 3.
inline void add_pooled_copy(Builder& b, const std::string& image, std::int64_t k,
                            std::int64_t channels, const std::string& out) {
  const auto pooled =
      b.op("AveragePool", {image},
           {onnx::attr_ints("kernel_shape", {k, k}), onnx::attr_ints("strides", {k, k})});
  std::vector<float> w(static_cast<std::size_t>(channels * 3), 0.0f);
  for (std::int64_t c = 0; c < channels; ++c) w[static_cast<std::size_t>(c * 3 + c % 3)] = 1.0f;
  b.op("Conv", {pooled, b.f32({channels, 3, 1, 1}, std::move(w))},
       {onnx::attr_ints("kernel_shape", {1, 1})}, out);
}

inline void apply_tweak(onnx::Model& m, const ContractTweak& tweak) {
  for (const auto& [name, type] : tweak.retype_inputs) {
    onnx::ValueInfo* input = nullptr;
    for (auto& v : m.inputs)
      if (v.name == name) input = &v;
    if (input == nullptr) throw std::invalid_argument("ContractTweak: no input '" + name + "'");
    const auto normal_type = input->elem_type;
    input->elem_type = type;
    // The graph reads the input only through a Cast back to its normal type, placed first to
    // keep the nodes in topological order.
    const std::string cast_out = name + "_as_" + std::to_string(static_cast<int>(normal_type));
    for (auto& n : m.nodes)
      for (auto& in : n.inputs)
        if (in == name) in = cast_out;
    onnx::Node cast;
    cast.op_type = "Cast";
    cast.name = "retype_" + name;
    cast.inputs = {name};
    cast.outputs = {cast_out};
    cast.attributes = {onnx::attr_int("to", static_cast<std::int64_t>(normal_type))};
    m.nodes.insert(m.nodes.begin(), std::move(cast));
  }
  for (const auto& [from, to] : tweak.rename) {
    bool found = false;
    for (const auto& v : m.inputs) found = found || v.name == from;
    for (const auto& v : m.outputs) found = found || v.name == from;
    if (!found) throw std::invalid_argument("ContractTweak: no input or output '" + from + "'");
    m.rename_value(from, to);
  }
}

}  // namespace tiny_sam_detail

inline void write_tiny_sam_encoder(const std::filesystem::path& path,
                                   const TinySamEncoderOptions& options = {},
                                   const ContractTweak& tweak = {}) {
  using namespace tiny_sam_detail;
  if (options.input_size % 16 != 0)
    throw std::invalid_argument("write_tiny_sam_encoder: input_size must be a multiple of 16");
  onnx::Model m = new_model("tiny_sam_encoder");
  Builder b(m);
  const std::int64_t s = options.input_size;
  m.add_input(options.input_name, onnx::ElemType::kFloat, {1, 3, s, s});
  add_pooled_copy(b, options.input_name, 16, options.embedding_channels, options.output_name);
  m.add_output(options.output_name, onnx::ElemType::kFloat,
               {1, options.embedding_channels, s / 16, s / 16});
  apply_tweak(m, tweak);
  m.save(path);
}

inline void write_tiny_sam_decoder(const std::filesystem::path& path,
                                   const TinySamDecoderParams& params = {},
                                   const ContractTweak& tweak = {}) {
  using namespace tiny_sam_detail;
  onnx::Model m = new_model("tiny_sam_decoder");
  Builder b(m);
  const std::int64_t mm = params.multimask_outputs ? 4 : 1;
  const onnx::Dim batch = params.dynamic_batch ? onnx::Dim("batch") : onnx::Dim(1);
  const auto f = onnx::ElemType::kFloat;
  m.add_input("image_embeddings", f, {1, 256, 64, 64});
  m.add_input("point_coords", f, {batch, "num_points", 2});
  m.add_input("point_labels", f, {batch, "num_points"});
  m.add_input("mask_input", f, {batch, 1, 256, 256});
  m.add_input("has_mask_input", f, {batch});
  m.add_input("orig_im_size", f, {2});

  std::vector<float> r2, g, iou;
  for (std::int64_t k = 0; k < mm; ++k) {
    const auto i = static_cast<std::size_t>(k);
    r2.push_back(params.radius[i] * params.radius[i]);
    g.push_back(params.softness[i]);
    iou.push_back(params.iou_base[i]);
  }

  const auto centre = prompt_centre(b, "point_coords", "point_labels");  // [B, 2], 1024-frame
  const auto scale =
      b.op("Div", {b.op("ReduceMax", {"orig_im_size"},
                        {onnx::attr_ints("axes", {0}), onnx::attr_int("keepdims", 1)}),
                   b.scalar(1024.0f)});                            // [1]
  const auto centre_px = b.op("Mul", {centre, scale});             // [B, 2], output pixels
  const auto cx = b.unsqueeze(b.column(centre_px, 0), {1, 2, 3});  // [B, 1, 1, 1]
  const auto cy = b.unsqueeze(b.column(centre_px, 1), {1, 2, 3});

  // Pixel grids of the output size, built at run time since H, W come from orig_im_size.
  const auto size = b.cast("orig_im_size", kInt64);  // truncates toward zero
  auto grid = [&](std::int64_t index, std::vector<std::int64_t> axes) {
    const auto n = b.op("Gather", {size, b.i64({}, {index})}, {onnx::attr_int("axis", 0)});
    const auto r = b.op("Range", {b.i64({}, {0}), n, b.i64({}, {1})});
    return b.unsqueeze(b.cast(r, kFloat), std::move(axes));
  };
  const auto ys = grid(0, {0, 1, 3});  // [1, 1, H, 1]
  const auto xs = grid(1, {0, 1, 2});  // [1, 1, 1, W]
  const auto d2 = b.op(
      "Add", {b.square(b.op("Sub", {xs, cx})), b.square(b.op("Sub", {ys, cy}))});  // [B, 1, H, W]
  b.op("Div", {b.op("Sub", {b.f32({1, mm, 1, 1}, r2), d2}), b.f32({1, mm, 1, 1}, g)}, {}, "masks");

  const auto cy_1024 = b.unsqueeze(b.column(centre, 1), {1});  // [B, 1]
  const auto drop =
      b.op("Div", {b.op("Mul", {cy_1024, b.scalar(params.iou_slope)}), b.scalar(1024.0f)});
  const auto unused =
      b.zero_from({{"image_embeddings", 4}, {"mask_input", 4}, {"has_mask_input", 1}});
  b.op("Add", {b.op("Sub", {b.f32({1, mm}, iou), drop}), unused}, {}, "iou_predictions");

  // Zeros of [B, M, 256, 256], B taken from the prompt.
  const auto b_dim =
      b.op("Shape", {"point_labels"}, {onnx::attr_int("start", 0), onnx::attr_int("end", 1)});
  const auto low_res_shape =
      b.op("Concat", {b_dim, b.i64({3}, {mm, 256, 256})}, {onnx::attr_int("axis", 0)});
  b.op("ConstantOfShape", {low_res_shape},
       {onnx::attr_tensor("value", onnx::float_tensor("zero", {1}, {0.0f}))}, "low_res_masks");

  m.add_output("masks", f, {batch, mm, "mask_height", "mask_width"});
  m.add_output("iou_predictions", f, {batch, mm});
  m.add_output("low_res_masks", f, {batch, mm, 256, 256});
  apply_tweak(m, tweak);
  m.save(path);
}

inline void write_tiny_sam2_encoder(const std::filesystem::path& path,
                                    const ContractTweak& tweak = {}) {
  using namespace tiny_sam_detail;
  onnx::Model m = new_model("tiny_sam2_encoder");
  Builder b(m);
  const auto f = onnx::ElemType::kFloat;
  m.add_input("image", f, {1, 3, 1024, 1024});
  add_pooled_copy(b, "image", 4, 32, "high_res_feats_0");
  add_pooled_copy(b, "image", 8, 64, "high_res_feats_1");
  add_pooled_copy(b, "image", 16, 256, "image_embed");
  m.add_output("high_res_feats_0", f, {1, 32, 256, 256});
  m.add_output("high_res_feats_1", f, {1, 64, 128, 128});
  m.add_output("image_embed", f, {1, 256, 64, 64});
  apply_tweak(m, tweak);
  m.save(path);
}

inline void write_tiny_sam2_decoder(const std::filesystem::path& path,
                                    const TinySam2DecoderParams& params = {},
                                    const ContractTweak& tweak = {}) {
  using namespace tiny_sam_detail;
  onnx::Model m = new_model("tiny_sam2_decoder");
  Builder b(m);
  const auto f = onnx::ElemType::kFloat;
  m.add_input("image_embed", f, {1, 256, 64, 64});
  m.add_input("high_res_feats_0", f, {1, 32, 256, 256});
  m.add_input("high_res_feats_1", f, {1, 64, 128, 128});
  m.add_input("point_coords", f, {"num_labels", "num_points", 2});
  m.add_input("point_labels", f, {"num_labels", "num_points"});
  m.add_input("mask_input", f, {"num_labels", 1, 256, 256});
  m.add_input("has_mask_input", f, {"num_labels"});

  std::vector<float> r2, g, iou;
  for (std::size_t k = 0; k < 3; ++k) {
    r2.push_back(params.radius[k] * params.radius[k]);
    g.push_back(params.softness[k]);
    iou.push_back(params.iou_base[k]);
  }
  // The low-res grid is always 256 x 256, so it is a constant.
  std::vector<float> idx(256);
  for (std::size_t i = 0; i < idx.size(); ++i) idx[i] = static_cast<float>(i);

  const auto centre = prompt_centre(b, "point_coords", "point_labels");  // [B, 2], 1024-frame
  const auto centre_lr = b.op("Div", {centre, b.scalar(4.0f)});          // low-res pixels
  const auto cx = b.unsqueeze(b.column(centre_lr, 0), {1, 2, 3});        // [B, 1, 1, 1]
  const auto cy = b.unsqueeze(b.column(centre_lr, 1), {1, 2, 3});
  const auto xs = b.f32({1, 1, 1, 256}, idx);
  const auto ys = b.f32({1, 1, 256, 1}, idx);
  const auto d2 = b.op("Add", {b.square(b.op("Sub", {xs, cx})),
                               b.square(b.op("Sub", {ys, cy}))});  // [B, 1, 256, 256]
  const auto logits =
      b.op("Div", {b.op("Sub", {b.f32({1, 3, 1, 1}, r2), d2}), b.f32({1, 3, 1, 1}, g)});
  b.op("Clip", {logits, b.scalar(-32.0f), b.scalar(32.0f)}, {}, "masks");

  const auto cy_1024 = b.unsqueeze(b.column(centre, 1), {1});  // [B, 1]
  const auto drop =
      b.op("Div", {b.op("Mul", {cy_1024, b.scalar(params.iou_slope)}), b.scalar(1024.0f)});
  const auto unused = b.zero_from({{"image_embed", 4},
                                   {"high_res_feats_0", 4},
                                   {"high_res_feats_1", 4},
                                   {"mask_input", 4},
                                   {"has_mask_input", 1}});
  b.op("Add", {b.op("Sub", {b.f32({1, 3}, iou), drop}), unused}, {}, "iou_predictions");

  m.add_output("masks", f, {"num_labels", 3, 256, 256});
  m.add_output("iou_predictions", f, {"num_labels", 3});
  apply_tweak(m, tweak);
  m.save(path);
}

}  // namespace ctxmap::test

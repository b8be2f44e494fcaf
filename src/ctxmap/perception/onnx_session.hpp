#pragma once
// ONNX Runtime behind a small interface: the shared library is loaded at run time (dlopen), so
// ctxmap builds and runs without it and a missing library is one error line when a model is first
// loaded, not a loader failure at start-up. One session per model file, created once and reused;
// Run is thread-safe, as ONNX Runtime guarantees.
//
// Which library: perception.segmentation.sam.onnxruntime_library when set, else the
// CTXMAP_ONNXRUNTIME_LIBRARY environment variable, else the library CMake found at build time
// (.deps/onnxruntime from scripts/setup, or ONNXRUNTIME_ROOT), else libonnxruntime.so.1 on the
// loader's path. The first library loaded serves the whole process.

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace ctxmap::perception {

enum class TensorType { kFloat, kInt64, kInt32, kBool, kOther };
std::string_view tensor_type_name(TensorType type);

// A model input or output as the model file declares it. dims: -1 where the size is symbolic or
// unknown (dim_names then holds the symbol, if any).
struct TensorInfo {
  std::string name;
  TensorType type = TensorType::kOther;
  std::vector<std::int64_t> dims;
  std::vector<std::string> dim_names;
};
// "FLOAT [1,256,64,64]", with symbols for symbolic dims: "FLOAT [batch,N,2]".
std::string describe(const TensorInfo& info);

// What ctxmap feeds a model or reads from it. dims: -1 accepts any size, a fixed size accepts a
// model dim of that size or a symbolic one.
struct TensorSpec {
  std::string name;
  TensorType type = TensorType::kFloat;
  std::vector<std::int64_t> dims;
};

// The version of the ONNX Runtime library this process uses, loading it first if needed (see the
// file comment for which one). Throws core::Error naming every library tried when none loads, or
// when ctxmap was built without the ONNX Runtime headers.
std::string onnxruntime_version(const std::string& library = {});
// Whether this build can run ONNX models at all (it found the headers at configure time).
bool built_with_onnxruntime();

class OnnxSession {
 public:
  // Loads the model. threads: intra-op threads, 0 = the machine's cores. Throws core::Error,
  // naming the model file, when the file is missing, is no ONNX model ONNX Runtime can run, or the
  // runtime cannot be loaded.
  OnnxSession(const std::filesystem::path& model, int threads, const std::string& library = {});
  ~OnnxSession();
  OnnxSession(const OnnxSession&) = delete;
  OnnxSession& operator=(const OnnxSession&) = delete;

  const std::filesystem::path& model() const;
  const std::vector<TensorInfo>& inputs() const;
  const std::vector<TensorInfo>& outputs() const;
  // The declared input or output of that name, or nullptr.
  const TensorInfo* input(std::string_view name) const;
  const TensorInfo* output(std::string_view name) const;

  // Checks that the model takes exactly these inputs and gives at least these outputs, by name,
  // element type, rank and size. Throws core::Error: "<model>: input 'point_coords': expected
  // FLOAT [1,-1,2], the model declares FLOAT [1,N,3]" (one line, the first mismatch).
  void check_contract(const std::vector<TensorSpec>& inputs,
                      const std::vector<TensorSpec>& outputs) const;

  // An input tensor over memory the caller keeps alive during run().
  struct Input {
    std::string name;
    TensorType type = TensorType::kFloat;
    std::vector<std::int64_t> shape;
    const void* data = nullptr;  // row-major, shape's element count x the type's size
  };
  // A FLOAT output in ONNX Runtime's own memory, no copy: a mask decoder's outputs are megabytes
  // per prompt. `storage` keeps the memory alive; views of `data` may share it.
  struct Output {
    std::vector<std::int64_t> shape;
    const float* data = nullptr;
    std::size_t size = 0;  // elements
    std::shared_ptr<const void> storage;
  };
  // Runs the model; outputs in the order asked. Throws core::Error naming the model when ONNX
  // Runtime rejects the inputs or fails.
  std::vector<Output> run(const std::vector<Input>& inputs,
                          const std::vector<std::string>& output_names) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ctxmap::perception

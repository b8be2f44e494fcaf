#include "ctxmap/perception/onnx_session.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "ctxmap/core/error.hpp"

#if CTXMAP_HAVE_ONNXRUNTIME
#include <dlfcn.h>
#include <onnxruntime_c_api.h>

#include <cstdlib>
#include <mutex>
#include <numeric>
#include <thread>
#include <utility>
#endif

namespace ctxmap::perception {

std::string_view tensor_type_name(TensorType type) {
  switch (type) {
    case TensorType::kFloat:
      return "FLOAT";
    case TensorType::kInt64:
      return "INT64";
    case TensorType::kInt32:
      return "INT32";
    case TensorType::kBool:
      return "BOOL";
    case TensorType::kOther:
      break;
  }
  return "other";
}

std::string describe(const TensorInfo& info) {
  std::string dims;
  for (std::size_t i = 0; i < info.dims.size(); ++i) {
    if (i) dims += ',';
    const bool named = i < info.dim_names.size() && !info.dim_names[i].empty();
    dims += info.dims[i] >= 0 ? std::to_string(info.dims[i]) : (named ? info.dim_names[i] : "?");
  }
  return fmt::format("{} [{}]", tensor_type_name(info.type), dims);
}

namespace {

std::string describe(const TensorSpec& spec) {
  std::string dims;
  for (std::size_t i = 0; i < spec.dims.size(); ++i) {
    if (i) dims += ',';
    dims += spec.dims[i] >= 0 ? std::to_string(spec.dims[i]) : "any";
  }
  return fmt::format("{} [{}]", tensor_type_name(spec.type), dims);
}

bool matches(const TensorInfo& info, const TensorSpec& spec) {
  if (info.type != spec.type || info.dims.size() != spec.dims.size()) return false;
  for (std::size_t i = 0; i < spec.dims.size(); ++i)
    if (spec.dims[i] >= 0 && info.dims[i] >= 0 && info.dims[i] != spec.dims[i]) return false;
  return true;
}

}  // namespace

#if CTXMAP_HAVE_ONNXRUNTIME

namespace {

// The API level ctxmap asks for: every function used here exists since ONNX Runtime 1.16, so an
// official release archive from 2023 on serves as well as the pinned 1.29.
constexpr std::uint32_t kApiLevel = 16;

struct Runtime {
  const OrtApi* api = nullptr;
  OrtEnv* env = nullptr;
  std::string library;
  std::string version;
};

std::vector<std::string> library_candidates(const std::string& configured) {
  if (!configured.empty()) return {configured};
  if (const char* env = std::getenv("CTXMAP_ONNXRUNTIME_LIBRARY"); env && *env) return {env};
  std::vector<std::string> out;
#ifdef CTXMAP_ONNXRUNTIME_DEFAULT_LIBRARY
  out.emplace_back(CTXMAP_ONNXRUNTIME_DEFAULT_LIBRARY);
#endif
  out.emplace_back("libonnxruntime.so.1");
  out.emplace_back("libonnxruntime.so");
  return out;
}

// Loaded once per process and never unloaded (ONNX Runtime's threads outlive any unload point).
const Runtime& runtime(const std::string& configured) {
  static std::mutex mutex;
  static std::unique_ptr<Runtime> loaded;
  const std::lock_guard lock(mutex);
  if (loaded) return *loaded;
  std::string tried;
  for (const std::string& path : library_candidates(configured)) {
    void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!handle) {
      const char* why = dlerror();
      tried += fmt::format("{}{} ({})", tried.empty() ? "" : "; ", path, why ? why : "not found");
      continue;
    }
    using GetApiBase = const OrtApiBase* (*)();
    const auto get_base = reinterpret_cast<GetApiBase>(dlsym(handle, "OrtGetApiBase"));
    const OrtApiBase* base = get_base ? get_base() : nullptr;
    if (!base) {
      tried +=
          fmt::format("{}{} (no OrtGetApiBase: not ONNX Runtime)", tried.empty() ? "" : "; ", path);
      continue;
    }
    const OrtApi* api = base->GetApi(kApiLevel);
    if (!api) {
      tried += fmt::format("{}{} (ONNX Runtime {} lacks API level {}; need 1.16 or later)",
                           tried.empty() ? "" : "; ", path, base->GetVersionString(), kApiLevel);
      continue;
    }
    auto r = std::make_unique<Runtime>();
    r->api = api;
    r->library = path;
    r->version = base->GetVersionString();
    // Every failure comes back as a status and becomes one error line; ONNX Runtime's own log
    // would print it a second time, between progress lines.
    if (OrtStatus* status = api->CreateEnv(ORT_LOGGING_LEVEL_FATAL, "ctxmap", &r->env)) {
      const std::string message = api->GetErrorMessage(status);
      api->ReleaseStatus(status);
      throw core::Error(
          fmt::format("ONNX Runtime {}: cannot create its environment: {}", path, message));
    }
    loaded = std::move(r);
    return *loaded;
  }
  throw core::Error(fmt::format(
      "ONNX Runtime not found: tried {} (run scripts/setup, or set CTXMAP_ONNXRUNTIME_LIBRARY or "
      "perception.segmentation.sam.onnxruntime_library to a libonnxruntime.so)",
      tried));
}

TensorType from_ort(ONNXTensorElementDataType t) {
  switch (t) {
    case ONNX_TENSOR_ELEMENT_DATA_TYPE_FLOAT:
      return TensorType::kFloat;
    case ONNX_TENSOR_ELEMENT_DATA_TYPE_INT64:
      return TensorType::kInt64;
    case ONNX_TENSOR_ELEMENT_DATA_TYPE_INT32:
      return TensorType::kInt32;
    case ONNX_TENSOR_ELEMENT_DATA_TYPE_BOOL:
      return TensorType::kBool;
    default:
      return TensorType::kOther;
  }
}

ONNXTensorElementDataType to_ort(TensorType t) {
  switch (t) {
    case TensorType::kFloat:
      return ONNX_TENSOR_ELEMENT_DATA_TYPE_FLOAT;
    case TensorType::kInt64:
      return ONNX_TENSOR_ELEMENT_DATA_TYPE_INT64;
    case TensorType::kInt32:
      return ONNX_TENSOR_ELEMENT_DATA_TYPE_INT32;
    case TensorType::kBool:
      return ONNX_TENSOR_ELEMENT_DATA_TYPE_BOOL;
    case TensorType::kOther:
      break;
  }
  return ONNX_TENSOR_ELEMENT_DATA_TYPE_UNDEFINED;
}

std::size_t element_size(TensorType t) {
  switch (t) {
    case TensorType::kFloat:
    case TensorType::kInt32:
      return 4;
    case TensorType::kInt64:
      return 8;
    case TensorType::kBool:
      return 1;
    case TensorType::kOther:
      break;
  }
  return 0;
}

}  // namespace

struct OnnxSession::Impl {
  const Runtime* rt = nullptr;
  std::filesystem::path model;
  OrtSession* session = nullptr;
  OrtMemoryInfo* memory = nullptr;
  std::vector<TensorInfo> inputs, outputs;

  // Throws the status's message, naming the model and what was being done.
  void check(OrtStatus* status, std::string_view doing) const {
    if (!status) return;
    const std::string message = rt->api->GetErrorMessage(status);
    rt->api->ReleaseStatus(status);
    throw core::Error(fmt::format("{}: {}", doing, message),
                      {.file = model.string(), .line = 0, .field = ""});
  }

  TensorInfo info_of(OrtTypeInfo* type_info, std::string name) const {
    TensorInfo info;
    info.name = std::move(name);
    ONNXType kind{};
    check(rt->api->GetOnnxTypeFromTypeInfo(type_info, &kind), "reading the model's tensors");
    if (kind != ONNX_TYPE_TENSOR) return info;  // kOther, no dims: fails every contract
    const OrtTensorTypeAndShapeInfo* t = nullptr;
    check(rt->api->CastTypeInfoToTensorInfo(type_info, &t), "reading the model's tensors");
    ONNXTensorElementDataType et{};
    check(rt->api->GetTensorElementType(t, &et), "reading the model's tensors");
    info.type = from_ort(et);
    std::size_t rank = 0;
    check(rt->api->GetDimensionsCount(t, &rank), "reading the model's tensors");
    info.dims.resize(rank);
    std::vector<const char*> symbols(rank, nullptr);
    check(rt->api->GetDimensions(t, info.dims.data(), rank), "reading the model's tensors");
    check(rt->api->GetSymbolicDimensions(t, symbols.data(), rank), "reading the model's tensors");
    for (std::size_t i = 0; i < rank; ++i) {
      info.dim_names.emplace_back(symbols[i] ? symbols[i] : "");
      if (info.dims[i] < 0) info.dims[i] = -1;
    }
    return info;
  }

  void read_signature() {
    OrtAllocator* allocator = nullptr;
    check(rt->api->GetAllocatorWithDefaultOptions(&allocator), "reading the model's tensors");
    for (const bool input : {true, false}) {
      std::size_t count = 0;
      check(input ? rt->api->SessionGetInputCount(session, &count)
                  : rt->api->SessionGetOutputCount(session, &count),
            "reading the model's tensors");
      for (std::size_t i = 0; i < count; ++i) {
        char* name = nullptr;
        check(input ? rt->api->SessionGetInputName(session, i, allocator, &name)
                    : rt->api->SessionGetOutputName(session, i, allocator, &name),
              "reading the model's tensors");
        const std::string owned = name;
        check(rt->api->AllocatorFree(allocator, name), "reading the model's tensors");
        OrtTypeInfo* type_info = nullptr;
        check(input ? rt->api->SessionGetInputTypeInfo(session, i, &type_info)
                    : rt->api->SessionGetOutputTypeInfo(session, i, &type_info),
              "reading the model's tensors");
        try {
          (input ? inputs : outputs).push_back(info_of(type_info, owned));
        } catch (...) {
          rt->api->ReleaseTypeInfo(type_info);
          throw;
        }
        rt->api->ReleaseTypeInfo(type_info);
      }
    }
  }

  ~Impl() {
    if (!rt) return;
    if (memory) rt->api->ReleaseMemoryInfo(memory);
    if (session) rt->api->ReleaseSession(session);
  }
};

bool built_with_onnxruntime() {
  return true;
}

std::string onnxruntime_version(const std::string& library) {
  return runtime(library).version;
}

OnnxSession::OnnxSession(const std::filesystem::path& model, int threads,
                         const std::string& library)
    : impl_(std::make_unique<Impl>()) {
  impl_->model = model;
  std::error_code ec;
  if (!std::filesystem::is_regular_file(model, ec))
    throw core::Error("no such model file", {.file = model.string(), .line = 0, .field = ""});
  impl_->rt = &runtime(library);
  const OrtApi& api = *impl_->rt->api;
  OrtSessionOptions* options = nullptr;
  impl_->check(api.CreateSessionOptions(&options), "ONNX Runtime session options");
  const int intra = threads > 0 ? threads : std::max(1u, std::thread::hardware_concurrency());
  OrtStatus* status = api.SetIntraOpNumThreads(options, intra);
  if (!status) status = api.SetInterOpNumThreads(options, 1);
  if (!status) status = api.SetSessionGraphOptimizationLevel(options, ORT_ENABLE_ALL);
  if (!status) status = api.CreateSession(impl_->rt->env, model.c_str(), options, &impl_->session);
  api.ReleaseSessionOptions(options);
  impl_->check(status, "ONNX Runtime cannot load the model");
  impl_->check(api.CreateCpuMemoryInfo(OrtArenaAllocator, OrtMemTypeDefault, &impl_->memory),
               "ONNX Runtime memory info");
  impl_->read_signature();
}

OnnxSession::~OnnxSession() = default;

const std::filesystem::path& OnnxSession::model() const {
  return impl_->model;
}
const std::vector<TensorInfo>& OnnxSession::inputs() const {
  return impl_->inputs;
}
const std::vector<TensorInfo>& OnnxSession::outputs() const {
  return impl_->outputs;
}

std::vector<OnnxSession::Output> OnnxSession::run(
    const std::vector<Input>& inputs, const std::vector<std::string>& output_names) const {
  const OrtApi& api = *impl_->rt->api;
  std::vector<OrtValue*> in_values, out_values(output_names.size(), nullptr);
  auto release = [&] {
    for (OrtValue* v : in_values) api.ReleaseValue(v);
    for (OrtValue* v : out_values)
      if (v) api.ReleaseValue(v);
  };
  try {
    std::vector<const char*> in_names, out_names;
    for (const Input& in : inputs) {
      const std::size_t count = std::accumulate(
          in.shape.begin(), in.shape.end(), std::size_t{1},
          [](std::size_t a, std::int64_t d) { return a * static_cast<std::size_t>(d); });
      OrtValue* value = nullptr;
      // ONNX Runtime does not write inputs; its C API just has no const overload.
      impl_->check(api.CreateTensorWithDataAsOrtValue(
                       impl_->memory, const_cast<void*>(in.data), count * element_size(in.type),
                       in.shape.data(), in.shape.size(), to_ort(in.type), &value),
                   fmt::format("input '{}'", in.name));
      in_values.push_back(value);
      in_names.push_back(in.name.c_str());
    }
    for (const std::string& n : output_names) out_names.push_back(n.c_str());
    impl_->check(api.Run(impl_->session, nullptr, in_names.data(), in_values.data(),
                         in_values.size(), out_names.data(), out_names.size(), out_values.data()),
                 "ONNX Runtime failed to run the model");
    std::vector<Output> out(output_names.size());
    for (std::size_t i = 0; i < out_values.size(); ++i) {
      OrtTensorTypeAndShapeInfo* shape = nullptr;
      impl_->check(api.GetTensorTypeAndShape(out_values[i], &shape), "reading an output");
      ONNXTensorElementDataType et{};
      std::size_t rank = 0, count = 0;
      OrtStatus* status = api.GetTensorElementType(shape, &et);
      if (!status) status = api.GetDimensionsCount(shape, &rank);
      out[i].shape.resize(rank);
      if (!status) status = api.GetDimensions(shape, out[i].shape.data(), rank);
      if (!status) status = api.GetTensorShapeElementCount(shape, &count);
      api.ReleaseTensorTypeAndShapeInfo(shape);
      impl_->check(status, "reading an output");
      if (et != ONNX_TENSOR_ELEMENT_DATA_TYPE_FLOAT)
        throw core::Error(fmt::format("output '{}' is not FLOAT", output_names[i]),
                          {.file = impl_->model.string(), .line = 0, .field = ""});
      void* data = nullptr;
      impl_->check(api.GetTensorMutableData(out_values[i], &data), "reading an output");
      out[i].data = static_cast<const float*>(data);
      out[i].size = count;
      const OrtApi* owner = &api;
      OrtValue* value = std::exchange(out_values[i], nullptr);  // storage owns it from here
      out[i].storage = std::shared_ptr<const void>(value, [owner](const void* v) {
        owner->ReleaseValue(static_cast<OrtValue*>(const_cast<void*>(v)));
      });
    }
    release();
    return out;
  } catch (...) {
    release();
    throw;
  }
}

#else  // built without the ONNX Runtime headers

struct OnnxSession::Impl {
  std::filesystem::path model;
  std::vector<TensorInfo> inputs, outputs;
};

namespace {
[[noreturn]] void unavailable() {
  throw core::Error(
      "this ctxmap was built without ONNX Runtime (run scripts/setup, which installs it into "
      ".deps/onnxruntime, or configure with -DONNXRUNTIME_ROOT=<an ONNX Runtime release>, then "
      "rebuild)");
}
}  // namespace

bool built_with_onnxruntime() {
  return false;
}
std::string onnxruntime_version(const std::string&) {
  unavailable();
}
OnnxSession::OnnxSession(const std::filesystem::path&, int, const std::string&) {
  unavailable();
}
OnnxSession::~OnnxSession() = default;
const std::filesystem::path& OnnxSession::model() const {
  return impl_->model;
}
const std::vector<TensorInfo>& OnnxSession::inputs() const {
  return impl_->inputs;
}
const std::vector<TensorInfo>& OnnxSession::outputs() const {
  return impl_->outputs;
}
std::vector<OnnxSession::Output> OnnxSession::run(const std::vector<Input>&,
                                                  const std::vector<std::string>&) const {
  unavailable();
}

#endif

const TensorInfo* OnnxSession::input(std::string_view name) const {
  for (const TensorInfo& t : inputs())
    if (t.name == name) return &t;
  return nullptr;
}

const TensorInfo* OnnxSession::output(std::string_view name) const {
  for (const TensorInfo& t : outputs())
    if (t.name == name) return &t;
  return nullptr;
}

void OnnxSession::check_contract(const std::vector<TensorSpec>& inputs,
                                 const std::vector<TensorSpec>& outputs) const {
  const std::string file = model().string();
  for (const bool is_input : {true, false}) {
    const char* kind = is_input ? "input" : "output";
    for (const TensorSpec& spec : is_input ? inputs : outputs) {
      const TensorInfo* info = is_input ? input(spec.name) : output(spec.name);
      if (!info) {
        std::string names;
        for (const TensorInfo& t : is_input ? this->inputs() : this->outputs())
          names += (names.empty() ? "'" : ", '") + t.name + "'";
        throw core::Error(fmt::format("no {} '{}' ({} expected); the model's {}s are {}", kind,
                                      spec.name, describe(spec), kind, names),
                          {.file = file, .line = 0, .field = ""});
      }
      if (!matches(*info, spec))
        throw core::Error(fmt::format("{} '{}': expected {}, the model declares {}", kind,
                                      spec.name, describe(spec), describe(*info)),
                          {.file = file, .line = 0, .field = ""});
    }
  }
  // ctxmap feeds exactly the inputs it knows; a model wanting more cannot run.
  for (const TensorInfo& t : this->inputs()) {
    const bool known = std::any_of(inputs.begin(), inputs.end(),
                                   [&](const TensorSpec& s) { return s.name == t.name; });
    if (!known)
      throw core::Error(fmt::format("input '{}' ({}) is not one ctxmap feeds", t.name, describe(t)),
                        {.file = file, .line = 0, .field = ""});
  }
}

}  // namespace ctxmap::perception

#include "compiler/spirv/GlslToSpirv.h"

#include <glslang/Public/ResourceLimits.h>
#include <glslang/Public/ShaderLang.h>
#include <glslang/SPIRV/GlslangToSpv.h>
#include <glslang/build_info.h>

#include <cstring>
#include <mutex>
#include <spirv-tools/libspirv.hpp>
#include <spirv-tools/optimizer.hpp>

#include "compiler/spirv/CacheFiles.h"

namespace tessera::spirv {

namespace {

// Bump when the compile pipeline changes in a way that alters the output for equal input.
constexpr uint32_t kCacheFormatVersion = 1;
constexpr uint32_t kCacheMagic = 0x56505354;  // "TSPV"
constexpr uint32_t kSpirvMagic = 0x07230203;

struct CacheHeader {
  uint32_t magic;
  uint32_t version;
  uint64_t key;
  uint64_t wordsHash;
  uint32_t wordCount;
  uint32_t reserved;
};

void initGlslangOnce() {
  static std::once_flag once;
  std::call_once(once, [] { glslang::InitializeProcess(); });
}

uint64_t cacheKey(const std::string& source, const GlslOptions& options) {
  // The options that change the output, plus the tool versions that produce it.
  std::string tag = "vk1.1/spv1.3/glslang" + std::to_string(GLSLANG_VERSION_MAJOR) + "." +
                    std::to_string(GLSLANG_VERSION_MINOR) + "." +
                    std::to_string(GLSLANG_VERSION_PATCH) + "/fmt" +
                    std::to_string(kCacheFormatVersion) +
                    (options.optimize        ? "/O"
                     : options.quickOptimize ? "/Oq"
                                             : "/O0");
  uint64_t h = hash64(tag.data(), tag.size());
  return hash64(source.data(), source.size(), h);
}

std::string cachePath(uint64_t key) {
  char name[32];
  std::snprintf(name, sizeof name, "%016llx.spv", static_cast<unsigned long long>(key));
  return cacheDirectory() + "/spirv/" + name;
}

// A damaged, truncated or foreign file is treated as a miss (and later rewritten).
bool loadCached(uint64_t key, std::vector<uint32_t>& words) {
  auto data = readFile(cachePath(key));
  if (!data || data->size() < sizeof(CacheHeader)) return false;
  CacheHeader h;
  std::memcpy(&h, data->data(), sizeof h);
  if (h.magic != kCacheMagic || h.version != kCacheFormatVersion || h.key != key) return false;
  if (h.wordCount < 5 || data->size() != sizeof h + size_t(h.wordCount) * 4) return false;
  words.resize(h.wordCount);
  std::memcpy(words.data(), data->data() + sizeof h, size_t(h.wordCount) * 4);
  if (words[0] != kSpirvMagic || hash64(words.data(), words.size() * 4) != h.wordsHash) {
    words.clear();
    return false;
  }
  return true;
}

void storeCached(uint64_t key, const std::vector<uint32_t>& words) {
  CacheHeader h{kCacheMagic,
                kCacheFormatVersion,
                key,
                hash64(words.data(), words.size() * 4),
                static_cast<uint32_t>(words.size()),
                0};
  std::vector<char> data(sizeof h + words.size() * 4);
  std::memcpy(data.data(), &h, sizeof h);
  std::memcpy(data.data() + sizeof h, words.data(), words.size() * 4);
  writeFileAtomically(cachePath(key), data.data(), data.size());  // best effort
}

const char* levelName(spv_message_level_t level) {
  switch (level) {
    case SPV_MSG_FATAL:
    case SPV_MSG_INTERNAL_ERROR:
    case SPV_MSG_ERROR:
      return "error";
    case SPV_MSG_WARNING:
      return "warning";
    default:
      return "info";
  }
}

spvtools::MessageConsumer collectInto(std::string& log) {
  return [&log](spv_message_level_t level, const char*, const spv_position_t& pos,
                const char* message) {
    log += std::string(levelName(level)) + ": " +
           (pos.index ? "word " + std::to_string(pos.index) + ": " : "") + message + "\n";
  };
}

}  // namespace

GlslResult compileCompute(const std::string& glslSource, const GlslOptions& options) {
  GlslResult result;
  const uint64_t key = cacheKey(glslSource, options);
  if (options.useCache && loadCached(key, result.spirv)) {
    result.ok = true;
    result.fromCache = true;
    return result;
  }

  initGlslangOnce();
  glslang::TShader shader(EShLangCompute);
  const char* text = glslSource.c_str();
  const int length = static_cast<int>(glslSource.size());
  const char* name = options.name.c_str();
  // Naming the string makes glslang write "ERROR: name:line: message".
  shader.setStringsWithLengthsAndNames(&text, &length, &name, 1);
  shader.setEntryPoint("main");
  shader.setEnvInput(glslang::EShSourceGlsl, EShLangCompute, glslang::EShClientVulkan, 100);
  shader.setEnvClient(glslang::EShClientVulkan, glslang::EShTargetVulkan_1_1);
  shader.setEnvTarget(glslang::EShTargetSpv, glslang::EShTargetSpv_1_3);
  const auto messages = static_cast<EShMessages>(EShMsgSpvRules | EShMsgVulkanRules);
  if (!shader.parse(GetDefaultResources(), 450, false, messages)) {
    result.log = shader.getInfoLog();
    result.log += shader.getInfoDebugLog();
    return result;
  }
  result.log = shader.getInfoLog();

  glslang::TProgram program;
  program.addShader(&shader);
  if (!program.link(messages)) {
    result.log += program.getInfoLog();
    return result;
  }

  std::vector<unsigned int> words;
  spv::SpvBuildLogger logger;
  glslang::SpvOptions spvOptions;
  spvOptions.disableOptimizer = true;  // spirv-opt runs below, with our pass selection
  spvOptions.validate = false;
  glslang::GlslangToSpv(*program.getIntermediate(EShLangCompute), words, &logger, &spvOptions);
  if (std::string messagesText = logger.getAllMessages(); !messagesText.empty())
    result.log += messagesText;

  if (options.optimize) {
    std::string optLog;
    spvtools::Optimizer optimizer(SPV_ENV_VULKAN_1_1);
    optimizer.SetMessageConsumer(collectInto(optLog));
    optimizer.RegisterPerformancePasses();
    std::vector<uint32_t> optimized;
    if (!optimizer.Run(words.data(), words.size(), &optimized)) {
      result.log += "ERROR: " + options.name + ": spirv-opt failed:\n" + optLog;
      return result;
    }
    words = std::move(optimized);
  } else if (options.quickOptimize) {
    std::string optLog;
    spvtools::Optimizer optimizer(SPV_ENV_VULKAN_1_1);
    optimizer.SetMessageConsumer(collectInto(optLog));
    optimizer.RegisterPass(spvtools::CreateWrapOpKillPass())
        .RegisterPass(spvtools::CreateMergeReturnPass())
        .RegisterPass(spvtools::CreateInlineExhaustivePass())
        .RegisterPass(spvtools::CreateEliminateDeadFunctionsPass())
        .RegisterPass(spvtools::CreatePrivateToLocalPass())
        .RegisterPass(spvtools::CreateLocalSingleBlockLoadStoreElimPass())
        .RegisterPass(spvtools::CreateLocalSingleStoreElimPass())
        .RegisterPass(spvtools::CreateSSARewritePass())
        .RegisterPass(spvtools::CreateAggressiveDCEPass());
    spvtools::OptimizerOptions runOptions;
    runOptions.set_run_validator(false);  // validated below, with the scalar block layout
    std::vector<uint32_t> optimized;
    if (!optimizer.Run(words.data(), words.size(), &optimized, runOptions)) {
      result.log += "ERROR: " + options.name + ": spirv-opt failed:\n" + optLog;
      return result;
    }
    words = std::move(optimized);
  }

  // Never hand the driver invalid SPIR-V: some drivers crash on it instead of failing.
  result.spirv.assign(words.begin(), words.end());
  if (std::string invalid = validate(result.spirv); !invalid.empty()) {
    result.log +=
        "ERROR: " + options.name + ": generated SPIR-V is invalid (spirv-val):\n" + invalid;
    result.spirv.clear();
    return result;
  }
  result.ok = true;
  if (options.useCache) storeCached(key, result.spirv);
  return result;
}

std::string validate(const std::vector<uint32_t>& spirv) {
  if (spirv.empty()) return "error: empty SPIR-V module\n";
  std::string log;
  spvtools::SpirvTools tools(SPV_ENV_VULKAN_1_1);
  tools.SetMessageConsumer(collectInto(log));
  spvtools::ValidatorOptions validatorOptions;
  // Block offsets are checked against scalar layout (GL_EXT_scalar_block_layout), which every
  // device Tessera targets supports (core in Vulkan 1.2, an extension on lavapipe's 1.1 path).
  validatorOptions.SetScalarBlockLayout(true);
  if (!tools.Validate(spirv.data(), spirv.size(), validatorOptions)) {
    if (log.empty()) log = "error: invalid SPIR-V module\n";
    return log;
  }
  return {};
}

}  // namespace tessera::spirv

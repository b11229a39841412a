#pragma once
/// The external validators of the export tests (scripts/validators: the Khronos glTF-Validator
/// and Ajv), run through Node.

#include <string>
#include <vector>

namespace sgf::testing {

/// Exit status and combined output of one validator run.
struct ValidatorResult {
    int status = -1;  ///< 0 valid, 1 invalid, 2 usage or unreadable; -1 did not run
    std::string out;
};

/// "" when Node and scripts/validators/node_modules are there, else what is missing and how to
/// install it (tests fail with this message rather than skip).
std::string ValidatorsMissing();

/// `node scripts/validators/validate-gltf.mjs FILES...`.
ValidatorResult ValidateGltf(const std::vector<std::string>& files);

/// `node scripts/validators/validate-json-schema.mjs SCHEMA FILES...`.
ValidatorResult ValidateJsonSchema(const std::string& schema,
                                   const std::vector<std::string>& files);

/// docs/graph.schema.json of the source tree.
std::string GraphSchemaPath();

}  // namespace sgf::testing

// Validates a .glb with the Khronos glTF Validator (npm `gltf-validator`, installed by .ci/run
// into target/ci-npm) and fails on any error. Usage: node .ci/validate_gltf.mjs FILE.glb
import { createRequire } from "node:module";
import { readFileSync } from "node:fs";

const require = createRequire(import.meta.url);
const validator = require("../target/ci-npm/node_modules/gltf-validator");

const file = process.argv[2];
if (!file) {
    console.error("usage: node .ci/validate_gltf.mjs FILE.glb");
    process.exit(2);
}
const report = await validator.validateBytes(new Uint8Array(readFileSync(file)), {
    uri: file,
    maxIssues: 0, // all of them
    // The .glb holds its buffer: any external resource is a failure.
    externalResourceFunction: (uri) => Promise.reject(new Error(`unexpected external resource ${uri}`)),
});
const { numErrors, numWarnings, numInfos, messages } = report.issues;
for (const m of messages.filter((m) => m.severity <= 1)) {
    console.error(`${m.severity === 0 ? "error" : "warning"} ${m.code} at ${m.pointer ?? ""}: ${m.message}`);
}
console.log(
    `${file}: glTF Validator ${report.validatorVersion}: ${numErrors} errors, ${numWarnings} warnings, ${numInfos} infos` +
        ` (${report.info?.totalVertexCount ?? "?"} vertices, ${report.info?.totalTriangleCount ?? "?"} triangles)`,
);
process.exit(numErrors === 0 ? 0 : 1);

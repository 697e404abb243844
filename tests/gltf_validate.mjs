// Validate a glTF/GLB file with the Khronos glTF validator; print its report's issue summary.
// Usage: node gltf_validate.mjs <path to the gltf-validator package> <file>
import fs from "node:fs";
import path from "node:path";
import { pathToFileURL } from "node:url";

const [packageDir, file] = process.argv.slice(2);
const validator = (await import(pathToFileURL(path.join(packageDir, "index.js")).href)).default;
const report = await validator.validateBytes(new Uint8Array(fs.readFileSync(file)), {
  uri: path.basename(file),
  format: file.endsWith(".glb") ? "glb" : "gltf",
  maxIssues: 100,
});
console.log(JSON.stringify(report.issues));

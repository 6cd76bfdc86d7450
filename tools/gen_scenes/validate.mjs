// Validates one glTF file with the Khronos glTF validator (npm package gltf-validator) and
// exits non-zero when it reports any error. Used by tests/unit/scene/scenes_test.cpp.
// Usage: node validate.mjs scene.gltf   (with gltf-validator installed next to this file)
import { readFile } from 'node:fs/promises';
import path from 'node:path';
import { createRequire } from 'node:module';

const require = createRequire(import.meta.url);
const validator = require('gltf-validator');
const file = process.argv[2];
const bytes = new Uint8Array(await readFile(file));
const report = await validator.validateBytes(bytes, {
    uri: path.basename(file),
    externalResourceFunction: (uri) =>
        readFile(path.resolve(path.dirname(file), decodeURIComponent(uri))).then((b) => new Uint8Array(b)),
});
for (const m of report.issues.messages) {
    if (m.severity === 0) console.error(`${file}: ${m.code} ${m.pointer ?? ''}: ${m.message}`);
}
process.exit(report.issues.numErrors === 0 ? 0 : 1);

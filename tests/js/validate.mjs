// Runs the Khronos glTF validator (npm gltf-validator) on each file given and prints a short
// report per file: the counts of errors, warnings, infos and hints, then every error and warning
// (code, JSON pointer, message). Exits 1 when any file has an error (or cannot be read or
// validated), 2 on usage errors, else 0. External resources (.bin, images) are loaded from the
// file's folder.
//   node tests/js/validate.mjs [--json] [--max-issues N] FILE...
//   --json prints the validator's full report(s) as JSON instead.
import fs from 'node:fs/promises';
import path from 'node:path';
import { createRequire } from 'node:module';

const require = createRequire(import.meta.url);
let validator;
try {
  validator = require('gltf-validator');
} catch (e) {
  console.error('validate.mjs: npm package gltf-validator is missing; run scripts/js-deps');
  process.exit(1);
}

const args = process.argv.slice(2);
let json = false;
let maxIssues = 0;
const files = [];
for (let i = 0; i < args.length; ++i) {
  if (args[i] === '--json') json = true;
  else if (args[i] === '--max-issues') maxIssues = Number(args[++i]);
  else if (args[i] === '--help' || args[i] === '-h') {
    console.log('usage: node validate.mjs [--json] [--max-issues N] FILE...');
    process.exit(0);
  } else files.push(args[i]);
}
if (files.length === 0 || !Number.isInteger(maxIssues) || maxIssues < 0) {
  console.error('usage: node validate.mjs [--json] [--max-issues N] FILE...');
  process.exit(2);
}

let failed = false;
for (const file of files) {
  let report;
  try {
    const bytes = await fs.readFile(file);
    report = await validator.validateBytes(new Uint8Array(bytes), {
      uri: path.basename(file),
      maxIssues,
      writeTimestamp: false,
      externalResourceFunction: (uri) =>
        fs.readFile(path.resolve(path.dirname(file), decodeURIComponent(uri))).then((data) => new Uint8Array(data)),
    });
  } catch (e) {
    console.error(`${file}: cannot validate: ${e}`);
    failed = true;
    continue;
  }
  const issues = report.issues;
  if (issues.numErrors > 0) failed = true;
  if (json) {
    console.log(JSON.stringify(report, null, 2));
    continue;
  }
  console.log(`${file}: ${issues.numErrors} errors, ${issues.numWarnings} warnings, ` +
              `${issues.numInfos} infos, ${issues.numHints} hints`);
  const names = ['error', 'warning', 'info', 'hint'];
  for (const m of issues.messages)
    if (m.severity <= 1) console.log(`  ${names[m.severity]} ${m.code} ${m.pointer ?? ''}: ${m.message}`);
}
process.exit(failed ? 1 : 0);

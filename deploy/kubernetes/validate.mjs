// Validates every manifest in this folder against the Kubernetes OpenAPI
// schema (kubernetes-models, pinned in package.json) and checks the
// Indexed-Job contract Ridgeline's shards rely on. Exit 0 when all pass.
import { readFileSync, readdirSync } from "node:fs";
import { dirname, join } from "node:path";
import { fileURLToPath } from "node:url";
import { parseAllDocuments } from "yaml";
import { Job } from "kubernetes-models/batch/v1";
import { PersistentVolumeClaim } from "kubernetes-models/v1";

const here = dirname(fileURLToPath(import.meta.url));
const models = { "batch/v1/Job": Job, "v1/PersistentVolumeClaim": PersistentVolumeClaim };
let failures = 0;
const fail = (file, message) => { console.error(`${file}: ${message}`); failures++; };

for (const file of readdirSync(here).filter((name) => name.endsWith(".yaml")).sort()) {
  for (const document of parseAllDocuments(readFileSync(join(here, file), "utf8"))) {
    if (document.errors.length) { fail(file, document.errors.join("; ")); continue; }
    const object = document.toJS();
    const Model = models[`${object.apiVersion}/${object.kind}`];
    if (!Model) { fail(file, `no schema for ${object.apiVersion} ${object.kind}`); continue; }
    try {
      new Model(object).validate();
    } catch (error) {
      fail(file, `${object.kind} ${object.metadata?.name}: ${error.message}`);
      continue;
    }
    if (object.kind === "Job" && object.metadata.name === "ridgeline-campaign") {
      const spec = object.spec;
      if (spec.completionMode !== "Indexed") fail(file, "campaign Job must use completionMode: Indexed");
      if (!(spec.backoffLimitPerIndex >= 1)) fail(file, "campaign Job needs backoffLimitPerIndex >= 1");
      const args = spec.template.spec.containers[0].args.join(" ");
      if (!args.includes(`/${spec.completions}"`)) fail(file, `--shard count must equal completions (${spec.completions})`);
    }
    console.log(`${file}: ${object.kind} ${object.metadata.name} valid`);
  }
}
if (failures) { console.error(`${failures} manifest problem(s)`); process.exit(1); }

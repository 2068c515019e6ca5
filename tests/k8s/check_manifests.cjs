#!/usr/bin/env node
// Checks the Kubernetes manifests of deploy/k8s/ as `kubectl kustomize`
// renders them (tests/k8s/manifests_test.sh renders them and runs this):
//
//   1. schema: every object against the Kubernetes API schema of the
//      kubernetes-models package, strictly: a field the schema does not know
//      is an error, as with the API server's strict field validation
//      (kubectl's default), which the package's own validate() does not do;
//   2. what an apply would refuse or a cluster would trip on, which no schema
//      sees: references (volumes, ConfigMaps and their keys, claims,
//      Secrets), selectors, Service ports, the workers' endpoint, the
//      NetworkPolicy, the entry point, namespaces;
//   3. agreement with the compose files: image, user, command word for word
//      (docker-compose.yml's ${VAR:-default} is the manifests' $(VAR)), the
//      variables' defaults, volumes, the grace period after SIGTERM.
//
//   node check_manifests.cjs REPO CACHE_DIR KUSTOMIZATION=RENDERED.yaml ...
//
// CACHE_DIR holds node_modules (kubernetes-models, yaml). KUSTOMIZATION is a
// folder relative to REPO. Prints one line per check (ok / not ok) and
// "K8sManifests: N passed, N failed"; exits 1 if any failed.
"use strict";

const fs = require("fs");
const path = require("path");
const { createRequire } = require("module");

const [repo, cacheDir, ...renderings] = process.argv.slice(2);
if (!repo || !cacheDir || renderings.length === 0) {
  console.error("usage: check_manifests.cjs REPO CACHE_DIR KUSTOMIZATION=RENDERED.yaml ...");
  process.exit(2);
}
const requireDep = createRequire(path.join(path.resolve(cacheDir), "package.json"));
const YAML = requireDep("yaml");

// Which compose files each kustomization stands for. `defaults`: its values
// (image, variables) are the compose files' defaults; without it only the
// command's words and variables must agree (an overlay that sets its own).
// A kustomization missing here fails the test: say what it mirrors.
const MIRRORS = {
  "deploy/k8s/base": { compose: ["docker-compose.yml"], defaults: true },
  "deploy/k8s/overlays/curve": {
    compose: ["docker-compose.yml", "docker-compose.curve.yml"],
    defaults: true,
  },
  "deploy/k8s/overlays/example": {
    compose: ["docker-compose.yml", "docker-compose.curve.yml"],
    defaults: false,
  },
};
// Compose service -> the workload and container that run it.
const SERVICES = {
  coordinator: { kind: "Job", name: "coordinator", container: "coordinator" },
  worker: { kind: "Deployment", name: "worker", container: "worker" },
};
// Secrets the user makes with `kubectl create secret` (docs/kubernetes.md,
// overlays/curve/kustomization.yaml); no manifest holds them.
const EXTERNAL_SECRETS = ["strider-coordinator-curve", "strider-worker-curve", "strider-curve-allow"];
const ENTRY_COMMAND = ["/bin/sh", "/etc/strider/entry.sh"];
const ENTRY_SCRIPT = "deploy/k8s/base/strider-entry.sh";

let passed = 0;
let failed = 0;
function check(name, fn) {
  let problems;
  try {
    problems = fn() || [];
  } catch (e) {
    problems = [String(e && e.stack ? e.stack : e)];
  }
  if (problems.length === 0) {
    passed++;
    console.log(`ok - ${name}`);
  } else {
    failed++;
    console.log(`not ok - ${name}`);
    for (const p of problems) console.log(`    ${p}`);
  }
}

// --- 1. The schema, strictly ----------------------------------------------

function modelClass(apiVersion, kind) {
  // kubernetes-models/v1/Service, kubernetes-models/apps/v1/Deployment, ...
  if (!/^([a-z0-9.-]+\/)?v[0-9]+((alpha|beta)[0-9]+)?$/.test(apiVersion) || !/^[A-Za-z]+$/.test(kind)) {
    throw new Error(`not an API type: apiVersion ${apiVersion}, kind ${kind}`);
  }
  let mod;
  try {
    mod = requireDep(`kubernetes-models/${apiVersion}/${kind}`);
  } catch (e) {
    throw new Error(`kubernetes-models has no schema for ${apiVersion} ${kind}: a typo in apiVersion or kind?`);
  }
  return mod[kind];
}

// The package's validators are compiled JSON schemas (ajv). Kubernetes'
// schemas do not forbid unknown properties, but the compiled code reads every
// property its schema names (and every key of a map), so whatever the
// validator never read is a field the schema does not know. A Proxy records
// the reads.
function tracked(value, at, reads) {
  if (value === null || typeof value !== "object") return value;
  return new Proxy(value, {
    get(target, key, receiver) {
      const v = Reflect.get(target, key, receiver);
      if (typeof key !== "string" || !Object.prototype.hasOwnProperty.call(target, key)) return v;
      const here = at.concat(key);
      reads.add(here.join("\0"));
      return tracked(v, here, reads);
    },
  });
}

function unreadFields(value, at, reads, out) {
  if (value === null || typeof value !== "object") return out;
  for (const key of Object.keys(value)) {
    const here = at.concat(key);
    if (reads.has(here.join("\0"))) {
      unreadFields(value[key], here, reads, out);
    } else {
      out.push(here.join("."));
    }
  }
  return out;
}

// The problems of one object against its schema: the package's messages, then
// the unknown fields.
function schemaProblems(obj) {
  const Model = modelClass(obj.apiVersion, obj.kind);
  const reads = new Set();
  try {
    Model.prototype.validate.call(tracked(obj, [], reads));
  } catch (e) {
    return [e.message];
  }
  return unreadFields(obj, [], reads, []).map(
    (f) => `${f}: unknown field (not in the ${obj.apiVersion} ${obj.kind} schema)`,
  );
}

// The check must be able to fail: broken copies of real objects are refused.
function checkSchemaCheckIsStrict(objects) {
  const deployment = objects.find((o) => o.kind === "Deployment");
  if (!deployment) return ["no Deployment to break"];
  const broken = [
    ["a typo'd field in spec", (d) => (d.spec.replica = 3)],
    ["a typo'd field in a container", (d) => (d.spec.template.spec.containers[0].imagePullPolicyy = "Always")],
    ["a field in the wrong place", (d) => (d.spec.template.spec.containers[0].replicas = 1)],
    ["a string for an integer", (d) => (d.spec.replicas = "3")],
    ["a bad quantity", (d) => (d.spec.template.spec.containers[0].resources = { requests: { cpu: "one" } })],
    ["a missing required field", (d) => delete d.spec.selector],
  ];
  const problems = [];
  for (const [what, breakIt] of broken) {
    const copy = structuredClone(deployment);
    breakIt(copy);
    if (schemaProblems(copy).length === 0) problems.push(`the schema check accepts ${what}`);
  }
  return problems;
}

// --- 2. What an apply or a cluster would trip on ---------------------------

function byKind(objects, kind) {
  return objects.filter((o) => o.kind === kind);
}
function named(objects, kind, name) {
  return objects.find((o) => o.kind === kind && o.metadata && o.metadata.name === name);
}
function workloads(objects) {
  return objects.filter((o) => ["Job", "Deployment", "StatefulSet"].includes(o.kind));
}
function podSpec(w) {
  return w.spec.template.spec;
}
function allContainers(spec) {
  return [...(spec.initContainers || []), ...spec.containers];
}
function selects(selector, labels) {
  return (
    selector &&
    Object.keys(selector).length > 0 &&
    Object.entries(selector).every(([k, v]) => labels && labels[k] === v)
  );
}
function label(o) {
  return `${o.kind}/${o.metadata.name}`;
}

function referenceProblems(objects, w) {
  const problems = [];
  const spec = podSpec(w);
  const volumes = new Map((spec.volumes || []).map((v) => [v.name, v]));
  for (const v of volumes.values()) {
    if (v.configMap && !named(objects, "ConfigMap", v.configMap.name)) {
      problems.push(`volume ${v.name}: no ConfigMap ${v.configMap.name}`);
    }
    if (v.persistentVolumeClaim && !named(objects, "PersistentVolumeClaim", v.persistentVolumeClaim.claimName)) {
      problems.push(`volume ${v.name}: no PersistentVolumeClaim ${v.persistentVolumeClaim.claimName}`);
    }
    if (v.secret && !EXTERNAL_SECRETS.includes(v.secret.secretName) && !named(objects, "Secret", v.secret.secretName)) {
      problems.push(`volume ${v.name}: no Secret ${v.secret.secretName}, nor one of those made by hand (${EXTERNAL_SECRETS.join(", ")})`);
    }
  }
  const containerNames = allContainers(spec).map((c) => c.name);
  for (const c of allContainers(spec)) {
    for (const m of c.volumeMounts || []) {
      if (!volumes.has(m.name)) problems.push(`container ${c.name}: mounts ${m.name}, which is no volume of the pod`);
    }
    for (const e of c.env || []) {
      const ref = e.valueFrom && e.valueFrom.configMapKeyRef;
      if (ref) {
        const cm = named(objects, "ConfigMap", ref.name);
        if (!cm) problems.push(`container ${c.name}: ${e.name} from ConfigMap ${ref.name}, which is not there`);
        else if (!ref.optional && !(cm.data && ref.key in cm.data)) problems.push(`container ${c.name}: ${e.name}: ConfigMap ${ref.name} has no key ${ref.key}`);
      }
      const field = e.valueFrom && e.valueFrom.resourceFieldRef;
      if (field && field.containerName && !containerNames.includes(field.containerName)) {
        problems.push(`container ${c.name}: ${e.name} from container ${field.containerName}, which the pod does not have`);
      }
    }
  }
  if (w.kind !== "Job" && !selects(w.spec.selector && w.spec.selector.matchLabels, w.spec.template.metadata.labels)) {
    problems.push("spec.selector does not select the pod template's labels");
  }
  const images = new Set(allContainers(spec).map((c) => c.image));
  if (images.size !== 1) problems.push(`containers of more than one image: ${[...images].join(", ")}`);
  if (w.kind === "Job" && w.spec.podFailurePolicy) {
    if (spec.restartPolicy !== "Never") problems.push("podFailurePolicy needs restartPolicy Never");
    for (const r of w.spec.podFailurePolicy.rules) {
      if (r.onExitCodes && r.onExitCodes.containerName && !spec.containers.some((c) => c.name === r.onExitCodes.containerName)) {
        problems.push(`podFailurePolicy names container ${r.onExitCodes.containerName}, which the pod does not have`);
      }
    }
  }
  return problems;
}

// The entry point: strider-entry.sh from a ConfigMap mounted at /etc/strider.
function entryProblems(objects, w) {
  const problems = [];
  const spec = podSpec(w);
  const script = fs.readFileSync(path.join(repo, ENTRY_SCRIPT), "utf8");
  for (const c of spec.containers) {
    if (JSON.stringify(c.command) !== JSON.stringify(ENTRY_COMMAND)) {
      problems.push(`container ${c.name}: command ${JSON.stringify(c.command)}, not ${JSON.stringify(ENTRY_COMMAND)}`);
      continue;
    }
    const mount = (c.volumeMounts || []).find((m) => m.mountPath === path.dirname(ENTRY_COMMAND[1]));
    const volume = mount && (spec.volumes || []).find((v) => v.name === mount.name);
    const cm = volume && volume.configMap && named(objects, "ConfigMap", volume.configMap.name);
    const text = cm && cm.data && cm.data[path.basename(ENTRY_COMMAND[1])];
    if (text !== script) problems.push(`container ${c.name}: ${ENTRY_COMMAND[1]} is not ${ENTRY_SCRIPT} from a mounted ConfigMap`);
  }
  return problems;
}

function serviceProblems(objects) {
  const problems = [];
  for (const s of byKind(objects, "Service")) {
    const targets = workloads(objects).filter((w) => selects(s.spec.selector, w.spec.template.metadata.labels));
    if (targets.length !== 1) {
      problems.push(`Service ${s.metadata.name} selects ${targets.length} workloads, not 1`);
      continue;
    }
    const ports = podSpec(targets[0]).containers.flatMap((c) => c.ports || []);
    for (const p of s.spec.ports) {
      const target = p.targetPort === undefined ? p.port : p.targetPort;
      if (!ports.some((cp) => cp.name === target || cp.containerPort === target)) {
        problems.push(`Service ${s.metadata.name} port ${p.port}: targetPort ${target} is no port of ${label(targets[0])}`);
      }
    }
  }
  return problems;
}

// The workers' --connect names a Service of the rendering (its own
// namespace: no dots) that leads to the coordinator's port.
function endpointProblems(objects) {
  const worker = named(objects, "Deployment", "worker");
  const coordinator = named(objects, "Job", "coordinator");
  if (!worker || !coordinator) return ["no Deployment/worker or Job/coordinator"];
  const args = podSpec(worker).containers.find((c) => c.name === "worker").args || [];
  const i = args.indexOf("--connect");
  const m = i >= 0 && /^tcp:\/\/([^:/]+):([0-9]+)$/.exec(args[i + 1] || "");
  if (!m) return [`the worker's --connect is not tcp://HOST:PORT: ${JSON.stringify(args)}`];
  const [, host, port] = m;
  if (host.includes(".")) return [`the worker connects to ${host}: a name with dots ties the manifests to one namespace or cluster`];
  const service = named(objects, "Service", host);
  if (!service) return [`the worker connects to ${host}, and no Service has that name`];
  if (!selects(service.spec.selector, coordinator.spec.template.metadata.labels)) return [`Service ${host} does not select the coordinator's pod`];
  if (!service.spec.ports.some((p) => p.port === Number(port))) return [`Service ${host} has no port ${port}`];
  const bind = podSpec(coordinator).containers[0].args.indexOf("--bind");
  const bound = /:([0-9]+)$/.exec(podSpec(coordinator).containers[0].args[bind + 1] || "");
  const p = service.spec.ports.find((q) => q.port === Number(port));
  const cport = podSpec(coordinator).containers[0].ports.find((q) => q.name === p.targetPort || q.containerPort === p.targetPort);
  if (!bound || !cport || Number(bound[1]) !== cport.containerPort) return [`the coordinator binds ${bound && bound[1]}, its Service leads to ${cport && cport.containerPort}`];
  return [];
}

function networkPolicyProblems(objects) {
  const coordinator = named(objects, "Job", "coordinator");
  const worker = named(objects, "Deployment", "worker");
  const problems = [];
  for (const np of byKind(objects, "NetworkPolicy")) {
    if (!selects(np.spec.podSelector.matchLabels, coordinator.spec.template.metadata.labels)) {
      problems.push(`NetworkPolicy ${np.metadata.name} does not select the coordinator's pod`);
    }
    const rules = np.spec.ingress || [];
    const workersIn = rules.some(
      (r) =>
        (r.from || []).some((f) => f.podSelector && !f.namespaceSelector && selects(f.podSelector.matchLabels, worker.spec.template.metadata.labels)) &&
        (r.ports || []).some((p) => p.port === 5555 || p.port === "zmq"),
    );
    if (!workersIn) problems.push(`NetworkPolicy ${np.metadata.name} does not let the workers reach port 5555`);
  }
  if (byKind(objects, "NetworkPolicy").length === 0) problems.push("no NetworkPolicy: the coordinator's port is open to every pod of the cluster");
  return problems;
}

function namespaceProblems(objects, kustomizationDir) {
  const k = YAML.parse(fs.readFileSync(path.join(repo, kustomizationDir, "kustomization.yaml"), "utf8"));
  const wanted = k.namespace; // undefined: -n at apply time
  const problems = [];
  for (const o of objects) {
    const ns = o.metadata.namespace;
    if (ns === "default") problems.push(`${label(o)} is in the namespace "default"`);
    else if (wanted === undefined && ns !== undefined) problems.push(`${label(o)} names namespace ${ns}: leave it to kubectl -n or an overlay`);
    else if (wanted !== undefined && ns !== wanted) problems.push(`${label(o)} is in namespace ${ns}, not the overlay's ${wanted}`);
  }
  for (const w of workloads(objects)) {
    for (const c of allContainers(podSpec(w))) {
      for (const text of [...(c.args || []), ...(c.env || []).map((e) => e.value || "")]) {
        if (/\.svc\b|\.cluster\.local\b/.test(text)) problems.push(`${label(w)} ${c.name}: ${text} names a namespace`);
      }
    }
  }
  return problems;
}

// --- 3. The compose files ---------------------------------------------------

// Services of the compose files, each override merged as compose does
// (command and other keys replaced, volumes merged by their container path).
function composeServices(files) {
  const services = {};
  for (const f of files) {
    const doc = YAML.parse(fs.readFileSync(path.join(repo, f), "utf8"), { merge: true });
    for (const [name, s] of Object.entries(doc.services || {})) {
      const merged = services[name] || {};
      for (const [key, value] of Object.entries(s)) {
        if (key === "volumes") {
          const byTarget = new Map((merged.volumes || []).map((v) => [volumeParts(v)[1], v]));
          for (const v of value) byTarget.set(volumeParts(v)[1], v);
          merged.volumes = [...byTarget.values()];
        } else {
          merged[key] = value;
        }
      }
      services[name] = merged;
    }
  }
  return services;
}

const COMPOSE_VAR = /\$\{([A-Za-z_][A-Za-z0-9_]*)(?:(:?-)([^}]*))?\}/g;

// A compose string with its variables as the manifests write them ($(VAR)),
// and the variables' defaults.
function composeTemplate(text, defaults) {
  return text.replace(COMPOSE_VAR, (_, name, op, dflt) => {
    defaults[name] = dflt === undefined ? "" : dflt;
    return `$(${name})`;
  });
}
function composeDefault(text) {
  return text.replace(COMPOSE_VAR, (_, name, op, dflt) => (dflt === undefined ? "" : dflt));
}
// SOURCE:TARGET[:MODE] of a compose volume, its variables at their defaults.
function volumeParts(v) {
  return composeDefault(v).split(":");
}
function words(text) {
  if (/["'\\]/.test(text)) throw new Error(`quotes in ${JSON.stringify(text)}: this test splits at blanks only`);
  return text.split(/\s+/).filter((w) => w !== "");
}

// A container's variables as the kubelet sets them.
function envValues(objects, spec, c) {
  const values = {};
  for (const e of c.env || []) {
    if (e.value !== undefined) values[e.name] = e.value;
    const ref = e.valueFrom && e.valueFrom.configMapKeyRef;
    if (ref) values[e.name] = named(objects, "ConfigMap", ref.name).data[ref.key];
    const field = e.valueFrom && e.valueFrom.resourceFieldRef;
    if (field) values[e.name] = String(resourceValue(spec, c, field));
  }
  return values;
}
function resourceValue(spec, c, field) {
  const target = field.containerName ? spec.containers.find((x) => x.name === field.containerName) : c;
  const [kind, resource] = field.resource.split(".");
  if (resource !== "cpu" || (field.divisor !== undefined && String(field.divisor) !== "1")) {
    throw new Error(`resourceFieldRef ${field.resource} divisor ${field.divisor}: only cpu with divisor 1 is modelled here`);
  }
  const q = String(((target.resources || {})[kind] || {}).cpu);
  const cores = /^[0-9.]+m$/.test(q) ? parseFloat(q) / 1000 : parseFloat(q);
  if (!(cores > 0)) throw new Error(`container ${target.name} has no ${field.resource}`);
  return Math.ceil(cores); // the kubelet rounds up
}
// $(VAR) of a defined variable is replaced, as the kubelet does; then the
// entry point splits into words.
function expand(arg, values) {
  return arg.replace(/\$\(([A-Za-z_][A-Za-z0-9_]*)\)/g, (all, name) => (name in values ? values[name] : all));
}

function composeProblems(objects, mirror, serviceName) {
  const services = composeServices(mirror.compose);
  const s = services[serviceName];
  const where = SERVICES[serviceName];
  const w = named(objects, where.kind, where.name);
  if (!s) return [`${mirror.compose.join(" + ")} has no service ${serviceName}`];
  if (!w) return [`no ${where.kind}/${where.name} for compose's ${serviceName}`];
  const spec = podSpec(w);
  const c = spec.containers.find((x) => x.name === where.container);
  if (!c) return [`${label(w)} has no container ${where.container}`];
  const problems = [];

  // The command's words and variables.
  const defaults = {};
  const composeWords = words(composeTemplate(s.command, defaults));
  const args = c.args || [];
  if (JSON.stringify(args) !== JSON.stringify(composeWords)) {
    problems.push(`args ${JSON.stringify(args)}`);
    problems.push(`compose command ${JSON.stringify(composeWords)} ($(VAR) for \${VAR:-default})`);
  }
  const values = envValues(objects, spec, c);
  for (const name of Object.keys(defaults)) {
    if (!(name in values)) problems.push(`${name} is used by the command and not set in the container's env (the kubelet would pass "$(${name})" as it is)`);
    else if (mirror.defaults && values[name] !== defaults[name]) problems.push(`${name} is ${JSON.stringify(values[name])}, compose's default ${JSON.stringify(defaults[name])}`);
  }
  for (const arg of args) {
    for (const m of arg.matchAll(/\$\(([A-Za-z_][A-Za-z0-9_]*)\)/g)) {
      if (!(m[1] in defaults)) problems.push(`$(${m[1]}) is not a variable of compose's command`);
    }
  }
  const k8sWords = args.flatMap((a) => words(expand(a, values)));
  if (mirror.defaults) {
    const expected = words(composeDefault(s.command));
    if (JSON.stringify(k8sWords) !== JSON.stringify(expected)) {
      problems.push(`runs strider ${k8sWords.join(" ")}; compose with its defaults: strider ${expected.join(" ")}`);
    }
  }
  console.log(`#   ${mirror.name} ${serviceName}: strider ${k8sWords.join(" ")}`);

  // The image and the user.
  if (mirror.defaults) {
    const image = composeDefault(s.image);
    for (const x of allContainers(spec)) {
      if (x.image !== image) problems.push(`container ${x.name}: image ${x.image}, compose's ${image}`);
    }
  }
  const [uid, gid] = composeDefault(s.user).split(":").map(Number);
  const sc = spec.securityContext || {};
  if (sc.runAsUser !== uid || sc.runAsGroup !== gid || sc.runAsNonRoot !== true) {
    problems.push(`the pod runs as ${sc.runAsUser}:${sc.runAsGroup} (runAsNonRoot ${sc.runAsNonRoot}), compose as ${uid}:${gid}`);
  }
  for (const x of allContainers(spec)) {
    const xs = x.securityContext || {};
    if ((xs.runAsUser !== undefined && xs.runAsUser !== uid) || (xs.runAsGroup !== undefined && xs.runAsGroup !== gid)) {
      problems.push(`container ${x.name} runs as another user`);
    }
  }

  // Volumes: each of compose's at the same path, read-only where compose's is.
  for (const v of s.volumes || []) {
    const [, target, mode] = volumeParts(v);
    const m = (c.volumeMounts || []).find((x) => x.mountPath === target);
    if (!m) problems.push(`compose mounts ${target}; ${where.container} does not`);
    else if ((mode === "ro") !== (m.readOnly === true)) problems.push(`${target}: read-only ${mode === "ro"} in compose, ${m.readOnly === true} here`);
    if (m && target === "/runs") {
      const vol = spec.volumes.find((x) => x.name === m.name);
      if (!vol.persistentVolumeClaim) problems.push("/runs is not on a PersistentVolumeClaim: a new pod could not resume");
    }
  }

  // SIGTERM: at least compose's time to checkpoint.
  if (s.stop_grace_period) {
    const grace = parseInt(s.stop_grace_period, 10);
    if (!(spec.terminationGracePeriodSeconds >= grace)) {
      problems.push(`terminationGracePeriodSeconds ${spec.terminationGracePeriodSeconds}, compose's stop_grace_period ${s.stop_grace_period}`);
    }
  }
  return problems;
}

// --- The checks --------------------------------------------------------------

const seen = new Set();
for (const pair of renderings) {
  const eq = pair.indexOf("=");
  const dir = pair.slice(0, eq).replace(/\/+$/, "");
  const file = pair.slice(eq + 1);
  seen.add(dir);
  let objects;
  check(`${dir}: renders to Kubernetes objects`, () => {
    const docs = YAML.parseAllDocuments(fs.readFileSync(file, "utf8"));
    const errors = docs.flatMap((d) => d.errors.map((e) => e.message));
    objects = docs.map((d) => d.toJS()).filter((o) => o !== null);
    if (objects.length === 0) errors.push("no objects");
    return errors;
  });
  if (!objects) continue;
  for (const o of objects) {
    check(`${dir}: ${o.apiVersion} ${label(o)} follows the Kubernetes API schema`, () => schemaProblems(o));
  }
  check(`${dir}: the schema check refuses broken objects`, () => checkSchemaCheckIsStrict(objects));
  for (const w of workloads(objects)) {
    check(`${dir}: ${label(w)} refers only to what exists`, () => referenceProblems(objects, w));
    check(`${dir}: ${label(w)} runs ${ENTRY_SCRIPT}`, () => entryProblems(objects, w));
  }
  check(`${dir}: each Service leads to a workload's port`, () => serviceProblems(objects));
  check(`${dir}: the workers' --connect reaches the coordinator`, () => endpointProblems(objects));
  check(`${dir}: only the workers may reach the coordinator`, () => networkPolicyProblems(objects));
  check(`${dir}: no namespace is fixed but the overlay's`, () => namespaceProblems(objects, dir));
  const mirror = MIRRORS[dir];
  check(`${dir}: says which compose files it mirrors`, () =>
    mirror ? [] : [`add ${dir} to MIRRORS in tests/k8s/check_manifests.cjs`],
  );
  if (!mirror) continue;
  for (const service of Object.keys(SERVICES)) {
    check(`${dir}: ${service} agrees with ${mirror.compose.join(" + ")}`, () =>
      composeProblems(objects, { ...mirror, name: dir }, service),
    );
  }
}
check("every kustomization the test knows was rendered", () =>
  Object.keys(MIRRORS)
    .filter((d) => !seen.has(d))
    .map((d) => `${d} was not rendered (removed? then remove it from MIRRORS)`),
);

console.log(`K8sManifests: ${passed} passed, ${failed} failed`);
process.exit(failed === 0 ? 0 : 1);

// Writes the Stanford bunny of the npm package `bunny` (public domain, Mikola Lysenko) as an
// ASCII PLY on stdout. Usage:  cd /tmp && npm pack bunny && tar xzf bunny-*.tgz &&
//   node convert_bunny.js /tmp/package/index.js > bunny_raw.ply
const bunny = require(process.argv[2] || "bunny");
const out = [];
out.push("ply", "format ascii 1.0", "comment Stanford bunny (npm package bunny 1.0.1)");
out.push(`element vertex ${bunny.positions.length}`, "property float x", "property float y",
         "property float z", `element face ${bunny.cells.length}`,
         "property list uchar int vertex_indices", "end_header");
for (const p of bunny.positions) out.push(p.join(" "));
for (const c of bunny.cells) out.push(`${c.length} ${c.join(" ")}`);
process.stdout.write(out.join("\n") + "\n");

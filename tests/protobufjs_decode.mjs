// Decodes the protobuf messages of a cablesim MCAP log with protobufjs, from the schema record's
// FileDescriptorSet (the way Foxglove reads a protobuf channel), and prints one JSON line per
// message: topic, log time, fields. Run from the folder of check.sh's npm packages (MCAP_TS_DIR).
import { McapIndexedReader } from "@mcap/core";
import { loadDecompressHandlers, protobufFromBinaryDescriptor } from "@mcap/support";
import { FileHandleReadable } from "@mcap/nodejs";
import { open } from "node:fs/promises";

const fh = await open(process.argv[2], "r");
const reader = await McapIndexedReader.Initialize({
  readable: new FileHandleReadable(fh), decompressHandlers: await loadDecompressHandlers(),
});
const types = new Map();
for (const [id, ch] of reader.channelsById) {
  const schema = reader.schemasById.get(ch.schemaId);
  if (ch.messageEncoding === "protobuf" && schema?.encoding === "protobuf") {
    types.set(id, protobufFromBinaryDescriptor(schema.data).lookupType(schema.name));
  }
}
for await (const msg of reader.readMessages()) {
  const type = types.get(msg.channelId);
  if (!type) continue;
  const fields = type.toObject(type.decode(msg.data), { arrays: false, defaults: true });
  const out = { topic: reader.channelsById.get(msg.channelId).topic, log_time: String(msg.logTime), fields };
  process.stdout.write(JSON.stringify(out) + "\n");
}
await fh.close();

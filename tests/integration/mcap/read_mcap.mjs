// Reads an MCAP file with @mcap/core (a reader hexapod-log did not write) twice: front to back
// with McapStreamReader (CRCs checked) and through the summary and chunk indexes with
// McapIndexedReader; decodes every message with Foxglove's own omgidl parser and CDR reader,
// as Foxglove does. Prints one JSON object: per channel its topic, schema and every message
// (sequence, log and publish time, data as hex), the first message decoded and how many
// decoded, and the message count per channel the indexed read found.
//   node read_mcap.mjs FILE.mcap    (NODE_PATH: the node_modules holding @mcap/core)
import { createRequire } from "node:module";
import { open, readFile } from "node:fs/promises";

const require = createRequire(import.meta.url);
const { McapStreamReader, McapIndexedReader } = require("@mcap/core");
const { parseIDL } = require("@foxglove/omgidl-parser");
const { MessageReader } = require("@foxglove/omgidl-serialization");

// JSON of a decoded message: bigints as numbers when exact, typed arrays as arrays.
const plain = (v) =>
  JSON.parse(
    JSON.stringify(v, (_, x) =>
      typeof x === "bigint" ? (BigInt(Number(x)) === x ? Number(x) : x.toString()) :
      ArrayBuffer.isView(x) ? Array.from(x, (e) => (typeof e === "bigint" ? Number(e) : e)) : x),
  );

const file = process.argv[2];
const bytes = await readFile(file);

const stream = new McapStreamReader({ validateCrcs: true });
stream.append(new Uint8Array(bytes.buffer, bytes.byteOffset, bytes.byteLength));
const schemas = new Map();
const channels = new Map();
let header = null;
let footer = false;
for (let rec; (rec = stream.nextRecord()); ) {
  switch (rec.type) {
    case "Header":
      header = { profile: rec.profile, library: rec.library };
      break;
    case "Schema":
      // The summary repeats the data section's schemas and channels: the same ids, kept once.
      if (schemas.has(rec.id)) break;
      schemas.set(rec.id, {
        name: rec.name,
        encoding: rec.encoding,
        data: new TextDecoder().decode(rec.data),
      });
      break;
    case "Channel": {
      if (channels.has(rec.id)) {
        if (channels.get(rec.id).topic !== rec.topic) throw new Error(`channel ${rec.id} redefined`);
        break;
      }
      const s = rec.schemaId === 0 ? null : schemas.get(rec.schemaId);
      if (rec.schemaId !== 0 && !s) throw new Error(`channel ${rec.id}: schema ${rec.schemaId} not seen before it`);
      channels.set(rec.id, {
        topic: rec.topic,
        message_encoding: rec.messageEncoding,
        metadata: Object.fromEntries(rec.metadata),
        schema: s,
        messages: [],
        reader: s ? new MessageReader(s.name, parseIDL(s.data)) : null,
        decoded: 0,
        first: null,
      });
      break;
    }
    case "Message": {
      const c = channels.get(rec.channelId);
      if (!c) throw new Error(`message on channel ${rec.channelId} before its Channel record`);
      c.messages.push({
        sequence: rec.sequence,
        log_time: rec.logTime.toString(),
        publish_time: rec.publishTime.toString(),
        data: Buffer.from(rec.data).toString("hex"),
      });
      if (c.reader) {
        const value = c.reader.readMessage(rec.data);
        if (c.decoded++ === 0) c.first = plain(value);
      }
      break;
    }
    case "Footer":
      footer = true;
      break;
  }
}
if (!stream.done()) throw new Error("stream reader: file not read to its end");

const fh = await open(file, "r");
const readable = {
  size: async () => BigInt(bytes.byteLength),
  read: async (offset, length) => {
    const buf = Buffer.alloc(Number(length));
    await fh.read(buf, 0, Number(length), Number(offset));
    return new Uint8Array(buf.buffer, buf.byteOffset, buf.byteLength);
  },
};
const indexed = await McapIndexedReader.Initialize({ readable });
const indexedCounts = {};
for await (const m of indexed.readMessages()) {
  const topic = indexed.channelsById.get(m.channelId).topic;
  indexedCounts[topic] = (indexedCounts[topic] ?? 0) + 1;
}
await fh.close();
const stats = indexed.statistics;

console.log(
  JSON.stringify({
    header,
    footer,
    channels: [...channels.values()].map(({ reader, ...c }) => c),
    indexed: {
      counts: indexedCounts,
      chunks: indexed.chunkIndexes.length,
      message_count: stats ? stats.messageCount.toString() : null,
    },
  }),
);

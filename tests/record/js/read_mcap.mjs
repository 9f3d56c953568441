// Reads an MCAP log with @mcap/core (the reader Foxglove uses) and prints what it holds as
// JSON, for tests/record/test_interop.py to compare with the Python reader.
//
//   node read_mcap.mjs FILE.mcap            indexed read (needs the footer and summary)
//   node read_mcap.mjs FILE.mcap --stream   stream read, record by record, as far as it goes
//   node read_mcap.mjs FILE.mcap --decode TOPIC   indexed read; also decode TOPIC's protobuf messages
//     with protobufjs from the schema's FileDescriptorSet (as Foxglove does) into "decoded"
//
// Output: {"mode", "topics": {topic: {schema, encoding, messages, monotonic, firstNs, lastNs}},
//          "metadata": {name: {...}}, "attachments": [names], "done": bool, "error": string|null}
// "done" (stream mode): the reader reached a valid footer.

import { open, readFile } from "node:fs/promises";
import { McapIndexedReader, McapStreamReader } from "@mcap/core";
import { decompress } from "fzstd";
import protobuf from "protobufjs";
import descriptor from "protobufjs/ext/descriptor/index.js";

// Chunks are zstd-compressed; @mcap/core leaves decompression to the caller.
const decompressHandlers = {
  zstd: (buffer, decompressedSize) => decompress(buffer, new Uint8Array(Number(decompressedSize))),
};

const [path, flag, decodeTopic] = process.argv.slice(2);
const decoded = [];
const types = new Map();

function decode(schema, data) {
  let type = types.get(schema.id);
  if (type === undefined) {
    const set = descriptor.FileDescriptorSet.decode(schema.data);
    type = protobuf.Root.fromDescriptor(set).lookupType(schema.name);
    types.set(schema.id, type);
  }
  return type.toObject(type.decode(data), { longs: String, defaults: true });
}
const topics = {};
const metadata = {};
const attachments = [];
let done = null;

function onMessage(channel, schema, message) {
  const t = (topics[channel.topic] ??= {
    schema: schema ? schema.name : "",
    encoding: channel.messageEncoding,
    messages: 0,
    monotonic: true,
    firstNs: null,
    lastNs: null,
  });
  const ns = message.logTime;
  if (t.lastNs !== null && ns < BigInt(t.lastNs)) t.monotonic = false;
  if (t.firstNs === null) t.firstNs = ns.toString();
  t.lastNs = ns.toString();
  t.messages += 1;
  if (flag === "--decode" && channel.topic === decodeTopic) decoded.push(decode(schema, message.data));
}

async function readIndexed() {
  const handle = await open(path, "r");
  try {
    const readable = {
      size: async () => BigInt((await handle.stat()).size),
      read: async (offset, size) => {
        const buf = new Uint8Array(Number(size));
        await handle.read(buf, 0, Number(size), Number(offset));
        return buf;
      },
    };
    const reader = await McapIndexedReader.Initialize({ readable, decompressHandlers });
    // Every topic is declared in the summary, also those without messages.
    for (const ch of reader.channelsById.values()) {
      const schema = reader.schemasById.get(ch.schemaId);
      topics[ch.topic] ??= {
        schema: schema ? schema.name : "", encoding: ch.messageEncoding, messages: 0,
        monotonic: true, firstNs: null, lastNs: null,
      };
    }
    // readMessages yields in log-time order, so "monotonic" is only informative in --stream
    // mode, which reads in file order.
    for await (const msg of reader.readMessages({ validateCrcs: true })) {
      const ch = reader.channelsById.get(msg.channelId);
      onMessage(ch, reader.schemasById.get(ch.schemaId), msg);
    }
    for await (const md of reader.readMetadata()) metadata[md.name] = Object.fromEntries(md.metadata);
    for await (const att of reader.readAttachments()) attachments.push(att.name);
  } finally {
    await handle.close();
  }
}

async function readStream() {
  const reader = new McapStreamReader({ decompressHandlers, validateCrcs: true });
  reader.append(new Uint8Array(await readFile(path)));
  const schemas = new Map();
  const channels = new Map();
  for (let rec; (rec = reader.nextRecord()); ) {
    if (rec.type === "Schema") schemas.set(rec.id, rec);
    else if (rec.type === "Channel") channels.set(rec.id, rec);
    else if (rec.type === "Message") {
      const ch = channels.get(rec.channelId);
      onMessage(ch, schemas.get(ch.schemaId), rec);
    } else if (rec.type === "Metadata") metadata[rec.name] = Object.fromEntries(rec.metadata);
    else if (rec.type === "Attachment") attachments.push(rec.name);
  }
  done = reader.done();
}

let error = null;
try {
  await (flag === "--stream" ? readStream() : readIndexed());
} catch (e) {
  error = String(e && e.message ? e.message : e);
}
// Exit only once stdout is flushed: a pipe takes 64 kB at a time.
const code = error && flag !== "--stream" ? 1 : 0;
process.stdout.write(
  JSON.stringify({ mode: flag === "--stream" ? "stream" : "indexed", topics, metadata, attachments, done, error,
                  decoded }) + "\n",
  () => process.exit(code),
);

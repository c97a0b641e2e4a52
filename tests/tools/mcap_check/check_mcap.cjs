// Reads an MCAP file with Foxglove's own libraries, independently of the writer under test:
// @mcap/core's indexed reader (footer, summary, chunk and message indexes, every CRC) and
// its stream reader (every record in file order), and @foxglove/omgidl-serialization to
// decode each channel's first message with the channel's OMG IDL schema, as Foxglove does.
// Prints one JSON object on stdout: profile, library, schema and channel counts, per
// channel the topic, schema, encoding, message count and first/last log time (ns, as
// strings), the first message decoded (BigInts as strings), and the stream reader's
// record counts. Exit 1 with a message on stderr if anything does not read.
//
// Usage: node check_mcap.cjs FILE.mcap
"use strict";
const fs = require("fs");
const { McapIndexedReader, McapStreamReader } = require("@mcap/core");
const { parseIDL } = require("@foxglove/omgidl-parser");
const { MessageReader } = require("@foxglove/omgidl-serialization");

function plain(value) {
  return JSON.parse(
    JSON.stringify(value, (_k, v) =>
      typeof v === "bigint" ? v.toString() : ArrayBuffer.isView(v) ? Array.from(v) : v,
    ),
  );
}

async function indexed(bytes) {
  const readable = {
    size: async () => BigInt(bytes.byteLength),
    read: async (offset, length) => bytes.subarray(Number(offset), Number(offset + length)),
  };
  const reader = await McapIndexedReader.Initialize({ readable });
  const channels = {};
  const decoders = new Map();
  for (const [id, ch] of reader.channelsById) {
    const schema = reader.schemasById.get(ch.schemaId);
    channels[id] = {
      topic: ch.topic,
      schema: schema.name,
      schema_encoding: schema.encoding,
      message_encoding: ch.messageEncoding,
      metadata: Object.fromEntries(ch.metadata),
      count: 0,
      first_log_ns: null,
      last_log_ns: null,
      first_message: null,
    };
    const definitions = parseIDL(new TextDecoder().decode(schema.data));
    decoders.set(id, new MessageReader(schema.name, definitions));
  }
  for await (const m of reader.readMessages()) {
    const c = channels[m.channelId];
    if (c.count === 0) {
      c.first_log_ns = m.logTime.toString();
      c.first_message = plain(decoders.get(m.channelId).readMessage(m.data));
    }
    c.last_log_ns = m.logTime.toString();
    c.count += 1;
  }
  return {
    profile: reader.header.profile,
    library: reader.header.library,
    schemas: reader.schemasById.size,
    channels: Object.values(channels),
    chunks: reader.chunkIndexes.length,
    statistics: plain(reader.statistics),
  };
}

function streamed(bytes) {
  const stream = new McapStreamReader({ validateCrcs: true });
  stream.append(bytes);
  const records = {};
  let record;
  while ((record = stream.nextRecord())) records[record.type] = (records[record.type] || 0) + 1;
  if (!stream.done()) throw new Error("stream reader: the file ended before its closing magic");
  return records;
}

async function main() {
  const file = process.argv[2];
  if (!file) throw new Error("usage: node check_mcap.cjs FILE.mcap");
  const bytes = new Uint8Array(fs.readFileSync(file));
  const result = await indexed(bytes);
  result.stream_records = streamed(bytes);
  process.stdout.write(JSON.stringify(result) + "\n");
}

main().catch((e) => {
  process.stderr.write(`check_mcap: ${e.message}\n`);
  process.exit(1);
});

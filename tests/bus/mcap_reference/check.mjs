// Reads an MCAP file written by nomo::bus::mcap::Writer with the reference TypeScript reader (@mcap/core) and
// compares what it finds with the expected content that nomo_mcap_sample wrote next to it.
//
//   node check.mjs FILE.mcap EXPECTED.json
//
// Two readers, two paths through the file: McapIndexedReader starts from the footer, checks the summary CRC, and
// reads messages through the chunk and message indexes (checking chunk CRCs); McapStreamReader parses every record
// front to back. The data section CRC is recomputed here, since neither reader checks it.
import { open, readFile } from "node:fs/promises";

import { crc32 } from "@foxglove/crc";
import { McapIndexedReader, McapStreamReader } from "@mcap/core";

const kOpcodeSchema = 0x03;
const kOpcodeChannel = 0x04;
const kOpcodeChunkIndex = 0x08;
const kOpcodeStatistics = 0x0b;
const kOpcodeDataEnd = 0x0f;
const kDataEndRecordSize = 1n + 8n + 4n;

class CheckFailure extends Error {}

function fail(message) {
  throw new CheckFailure(message);
}

function show(value) {
  return typeof value === "bigint" ? `${value}n` : JSON.stringify(value);
}

function expectEqual(actual, expected, what) {
  if (actual !== expected) fail(`${what}: found ${show(actual)}, expected ${show(expected)}`);
}

function hex(bytes) {
  return Buffer.from(bytes.buffer, bytes.byteOffset, bytes.byteLength).toString("hex");
}

// FNV-1a 64, as mcap_sample.cc computes it.
function fnv1a64(bytes) {
  let hash = 0xcbf29ce484222325n;
  for (const b of bytes) {
    hash = ((hash ^ BigInt(b)) * 0x100000001b3n) & 0xffffffffffffffffn;
  }
  return hash.toString(16).padStart(16, "0");
}

function checkSchema(schema, expected, where) {
  const what = `${where} schema ${expected.id}`;
  expectEqual(schema.id, expected.id, `${what} id`);
  expectEqual(schema.name, expected.name, `${what} name`);
  expectEqual(schema.encoding, expected.encoding, `${what} encoding`);
  expectEqual(hex(schema.data), expected.data_hex, `${what} data`);
}

function checkChannel(channel, expected, where) {
  const what = `${where} channel ${expected.id}`;
  expectEqual(channel.id, expected.id, `${what} id`);
  expectEqual(channel.schemaId, expected.schema_id, `${what} schema id`);
  expectEqual(channel.topic, expected.topic, `${what} topic`);
  expectEqual(channel.messageEncoding, expected.message_encoding, `${what} message encoding`);
  const expectedMetadata = Object.entries(expected.metadata);
  expectEqual(channel.metadata.size, expectedMetadata.length, `${what} metadata size`);
  for (const [key, value] of expectedMetadata) {
    expectEqual(channel.metadata.get(key), value, `${what} metadata[${show(key)}]`);
  }
}

function checkMessages(messages, expectedMessages, where) {
  expectEqual(messages.length, expectedMessages.length, `${where} message count`);
  messages.forEach((message, i) => {
    const expected = expectedMessages[i];
    const what = `${where} message ${i}`;
    expectEqual(message.channelId, expected.channel_id, `${what} channel id`);
    expectEqual(message.sequence, expected.sequence, `${what} sequence`);
    expectEqual(message.logTime, BigInt(expected.log_time), `${what} log time`);
    expectEqual(message.publishTime, BigInt(expected.publish_time), `${what} publish time`);
    expectEqual(message.data.byteLength, expected.size, `${what} data size`);
    expectEqual(fnv1a64(message.data), expected.fnv1a64, `${what} data FNV-1a 64`);
  });
}

function byId(items, where) {
  const map = new Map();
  for (const item of items) {
    if (map.has(item.id)) fail(`${where}: id ${item.id} listed twice`);
    map.set(item.id, item);
  }
  return map;
}

// Parses a byte range with the stream reader (no magic) and returns its records.
function parseRecords(bytes) {
  const stream = new McapStreamReader({ noMagicPrefix: true });
  stream.append(bytes);
  const records = [];
  for (let record; (record = stream.nextRecord()); ) records.push(record);
  if (stream.bytesRemaining() !== 0) fail(`${stream.bytesRemaining()} bytes left over after the last record`);
  return records;
}

async function checkIndexed(path, bytes, expected) {
  const handle = await open(path, "r");
  try {
    const fileSize = BigInt(bytes.byteLength);
    const readable = {
      size: async () => fileSize,
      read: async (offset, length) => {
        if (offset < 0n || length < 0n || offset + length > fileSize) {
          fail(`indexed reader asked for bytes [${offset}, ${offset + length}) of a ${fileSize}-byte file`);
        }
        const buffer = new Uint8Array(Number(length));
        const { bytesRead } = await handle.read(buffer, 0, buffer.byteLength, Number(offset));
        if (bytesRead !== buffer.byteLength) fail(`short read at byte ${offset}`);
        return buffer;
      },
    };
    const reader = await McapIndexedReader.Initialize({ readable });
    const where = "indexed reader:";

    expectEqual(reader.header.profile, expected.profile, `${where} header profile`);
    expectEqual(reader.header.library, expected.library, `${where} header library`);
    // A zero CRC would mean "not checked"; ours must be there and (Initialize has verified it) right.
    if (reader.footer.summaryCrc === 0) fail(`${where} footer summary CRC is 0, so it was not checked`);
    if (reader.footer.summaryOffsetStart === 0n) fail(`${where} footer has no summary offset section`);

    expectEqual(reader.dataEndOffset, reader.footer.summaryStart - kDataEndRecordSize, `${where} Data End offset`);
    expectEqual(bytes[Number(reader.dataEndOffset)], kOpcodeDataEnd, `${where} opcode at the Data End offset`);
    if (reader.dataSectionCrc === undefined) fail(`${where} Data End has no data section CRC`);
    const dataSectionCrc = crc32(bytes.subarray(0, Number(reader.dataEndOffset)));
    expectEqual(reader.dataSectionCrc, dataSectionCrc, `${where} data section CRC (bytes [0, Data End))`);

    const expectedSchemas = byId(expected.schemas, "expected schemas");
    expectEqual(reader.schemasById.size, expectedSchemas.size, `${where} summary schema count`);
    for (const [id, schema] of expectedSchemas) {
      const found = reader.schemasById.get(id);
      if (!found) fail(`${where} summary lacks schema ${id}`);
      checkSchema(found, schema, `${where} summary`);
    }
    const expectedChannels = byId(expected.channels, "expected channels");
    expectEqual(reader.channelsById.size, expectedChannels.size, `${where} summary channel count`);
    for (const [id, channel] of expectedChannels) {
      const found = reader.channelsById.get(id);
      if (!found) fail(`${where} summary lacks channel ${id}`);
      checkChannel(found, channel, `${where} summary`);
    }

    const stats = reader.statistics;
    if (!stats) fail(`${where} summary has no Statistics record`);
    const messages = expected.messages;
    const logTimes = messages.map((m) => BigInt(m.log_time));
    const minTime = logTimes.reduce((a, b) => (b < a ? b : a));
    const maxTime = logTimes.reduce((a, b) => (b > a ? b : a));
    expectEqual(stats.messageCount, BigInt(messages.length), `${where} statistics message count`);
    expectEqual(stats.schemaCount, expectedSchemas.size, `${where} statistics schema count`);
    expectEqual(stats.channelCount, expectedChannels.size, `${where} statistics channel count`);
    expectEqual(stats.attachmentCount, 0, `${where} statistics attachment count`);
    expectEqual(stats.metadataCount, 0, `${where} statistics metadata count`);
    expectEqual(stats.chunkCount, reader.chunkIndexes.length, `${where} statistics chunk count vs chunk indexes`);
    if (stats.chunkCount < 2) fail(`${where} only ${stats.chunkCount} chunk(s); the sample should need several`);
    expectEqual(stats.messageStartTime, minTime, `${where} statistics message start time`);
    expectEqual(stats.messageEndTime, maxTime, `${where} statistics message end time`);
    const counts = new Map();
    for (const m of messages) counts.set(m.channel_id, (counts.get(m.channel_id) ?? 0n) + 1n);
    expectEqual(stats.channelMessageCounts.size, counts.size, `${where} statistics channel message count entries`);
    for (const [id, count] of counts) {
      expectEqual(stats.channelMessageCounts.get(id), count, `${where} statistics message count of channel ${id}`);
    }

    let previousEnd = 0n;
    reader.chunkIndexes.forEach((index, i) => {
      const what = `${where} chunk index ${i}`;
      expectEqual(index.compression, "", `${what} compression`);
      expectEqual(index.compressedSize, index.uncompressedSize, `${what} compressed size`);
      if (index.chunkStartOffset < previousEnd) fail(`${what} overlaps the chunk before it`);
      if (index.messageStartTime > index.messageEndTime) fail(`${what} starts after it ends`);
      previousEnd = index.chunkStartOffset + index.chunkLength + index.messageIndexLength;
    });
    if (previousEnd > reader.dataEndOffset) fail(`${where} the last chunk runs past Data End`);

    // Each summary group must hold exactly the records of its opcode.
    const groups = new Map([
      [kOpcodeSchema, ["Schema", expectedSchemas.size]],
      [kOpcodeChannel, ["Channel", expectedChannels.size]],
      [kOpcodeStatistics, ["Statistics", 1]],
      [kOpcodeChunkIndex, ["ChunkIndex", reader.chunkIndexes.length]],
    ]);
    expectEqual(reader.summaryOffsetsByOpcode.size, groups.size, `${where} summary offset count`);
    for (const [opcode, [type, count]] of groups) {
      const offset = reader.summaryOffsetsByOpcode.get(opcode);
      if (!offset) fail(`${where} no summary offset for the ${type} group`);
      const start = Number(offset.groupStart);
      const records = parseRecords(bytes.subarray(start, start + Number(offset.groupLength)));
      expectEqual(records.length, count, `${where} ${type} group record count`);
      for (const record of records) expectEqual(record.type, type, `${where} record type in the ${type} group`);
    }

    // The indexed reader gives the messages in log-time order (through the message indexes), the file
    // need not have them so (beliefs of several agents at one time, the truth a moment behind): both
    // sides are compared in (log time, channel, sequence) order.
    const read = [];
    for await (const message of reader.readMessages({ validateCrcs: true })) read.push(message);
    const key = (time, channel, sequence) => [BigInt(time), Number(channel), Number(sequence)];
    const order = (a, b) => (a[0] < b[0] ? -1 : a[0] > b[0] ? 1 : a[1] - b[1] || a[2] - b[2]);
    read.sort((a, b) => order(key(a.logTime, a.channelId, a.sequence), key(b.logTime, b.channelId, b.sequence)));
    const byTime = [...messages].sort((a, b) => order(key(a.log_time, a.channel_id, a.sequence), key(b.log_time, b.channel_id, b.sequence)));
    checkMessages(read, byTime, where);
    return { chunks: reader.chunkIndexes.length, dataSectionCrc, dataEndOffset: reader.dataEndOffset };
  } finally {
    await handle.close();
  }
}

function checkStream(bytes, expected, indexed) {
  const where = "stream reader:";
  const stream = new McapStreamReader({ includeChunks: true, validateCrcs: true });
  stream.append(bytes);
  const expectedSchemas = byId(expected.schemas, "expected schemas");
  const expectedChannels = byId(expected.channels, "expected channels");
  const counts = new Map();
  const messages = [];
  let indexedMessages = 0;
  let first = true;
  for (let record; (record = stream.nextRecord()); ) {
    if (first) expectEqual(record.type, "Header", `${where} first record`);
    first = false;
    counts.set(record.type, (counts.get(record.type) ?? 0) + 1);
    switch (record.type) {
      case "Header":
        expectEqual(record.profile, expected.profile, `${where} header profile`);
        expectEqual(record.library, expected.library, `${where} header library`);
        break;
      case "Schema": {
        const schema = expectedSchemas.get(record.id);
        if (!schema) fail(`${where} unexpected schema ${record.id}`);
        checkSchema(record, schema, where);
        break;
      }
      case "Channel": {
        const channel = expectedChannels.get(record.id);
        if (!channel) fail(`${where} unexpected channel ${record.id}`);
        checkChannel(record, channel, where);
        break;
      }
      case "Message":
        messages.push(record);
        break;
      case "MessageIndex":
        indexedMessages += record.records.length;
        break;
      case "DataEnd":
        expectEqual(record.dataSectionCrc, indexed.dataSectionCrc, `${where} data section CRC`);
        break;
      case "Unknown":
        fail(`${where} unknown opcode ${record.opcode}`);
        break;
      default:
        break;
    }
  }
  if (!stream.done()) fail(`${where} stopped before the footer and closing magic`);
  const expectCount = (type, count) => expectEqual(counts.get(type) ?? 0, count, `${where} number of ${type} records`);
  expectCount("Header", 1);
  expectCount("Footer", 1);
  expectCount("DataEnd", 1);
  expectCount("Statistics", 1);
  expectCount("Chunk", indexed.chunks);
  expectCount("ChunkIndex", indexed.chunks);
  expectCount("SummaryOffset", 4);
  // Each schema and channel once in the chunk where it is first used and once in the summary.
  expectCount("Schema", 2 * expectedSchemas.size);
  expectCount("Channel", 2 * expectedChannels.size);
  expectEqual(indexedMessages, expected.messages.length, `${where} entries in Message Index records`);
  checkMessages(messages, expected.messages, where);
}

async function main() {
  const [path, expectedPath] = process.argv.slice(2);
  if (!path || !expectedPath || process.argv.length !== 4) {
    console.error("usage: node check.mjs FILE.mcap EXPECTED.json");
    process.exit(2);
  }
  const version = JSON.parse(
    await readFile(new URL("./node_modules/@mcap/core/package.json", import.meta.url), "utf8"),
  ).version;
  try {
    const expected = JSON.parse(await readFile(expectedPath, "utf8"));
    const bytes = new Uint8Array(await readFile(path));
    const indexed = await checkIndexed(path, bytes, expected);
    checkStream(bytes, expected, indexed);
    console.log(
      `mcap reference check OK (@mcap/core ${version}): ${path}: ${bytes.byteLength} bytes, ` +
        `${expected.schemas.length} schemas, ${expected.channels.length} channels, ` +
        `${expected.messages.length} messages in ${indexed.chunks} chunks; indexed and stream readers match ` +
        `${expectedPath}; summary, chunk and data section (0x${indexed.dataSectionCrc.toString(16)}) CRCs verified`,
    );
  } catch (error) {
    const kind = error instanceof CheckFailure ? "" : "@mcap/core rejected the file: ";
    console.error(`mcap reference check FAILED (@mcap/core ${version}): ${path}: ${kind}${error.message}`);
    process.exit(1);
  }
}

await main();

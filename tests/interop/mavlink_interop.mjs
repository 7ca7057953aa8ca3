// SPDX-License-Identifier: Apache-2.0
// MAVLink interoperability with node-mavlink, both directions.
//   node mavlink_interop.mjs TOOL WORKDIR
// 1. frames boundloc encodes (TOOL encode) are split, CRC-checked and decoded by
//    node-mavlink to the same field values;
// 2. frames node-mavlink encodes (v2, truncated, v1, signed) decode with boundloc
//    (TOOL decode) to the same values; a frame with a broken CRC is rejected by both, and a
//    replayed signed frame by boundloc (the signing timestamp rule);
// 3. signatures are also recomputed here with Node's own crypto, over the exact bytes:
//    MAVLink's SHA-256(key || frame || link id || timestamp) of our signed frames, and the
//    HMAC-SHA-256 of our signed cooperative frames (TOOL coop).
import { execFileSync } from 'node:child_process'
import { createHash, createHmac } from 'node:crypto'
import { readFileSync, writeFileSync } from 'node:fs'
import { PassThrough } from 'node:stream'
import { join } from 'node:path'
import {
  MavLinkPacketSplitter, MavLinkPacketParser, MavLinkProtocolV1, MavLinkProtocolV2,
  MavLinkPacketSignature, minimal, common,
} from 'node-mavlink'

const [tool, work] = process.argv.slice(2)
const REGISTRY = { ...minimal.REGISTRY, ...common.REGISTRY }
const KEY = MavLinkPacketSignature.key('boundloc-test')
let failures = 0, checks = 0, signedChecked = 0

function same(a, b) {
  if (typeof a === 'bigint') a = a.toString()
  if (typeof b === 'bigint') b = b.toString()
  if (a === 'NaN') a = NaN
  if (b === 'NaN') b = NaN
  if (Array.isArray(a) || Array.isArray(b)) {
    if (!Array.isArray(a) || !Array.isArray(b) || a.length !== b.length) return false
    return a.every((x, i) => same(x, b[i]))
  }
  if (typeof a === 'number' && typeof b === 'number') return a === b || (Number.isNaN(a) && Number.isNaN(b))
  return String(a) === String(b)
}
function check(cond, what) {
  checks++
  if (!cond) { failures++; console.error('MISMATCH: ' + what) }
}

async function parseWithNode(buf) {
  const src = new PassThrough()
  const out = []
  const done = new Promise(resolve => {
    src.pipe(new MavLinkPacketSplitter()).pipe(new MavLinkPacketParser())
      .on('data', p => out.push(p)).on('end', resolve)
  })
  for (let i = 0; i < buf.length; i += 23) src.write(buf.subarray(i, i + 23))
  src.end()
  await done
  return out
}

// ---- 1. ours -> node-mavlink
execFileSync(tool, ['encode', join(work, 'ours.bin'), join(work, 'ours.json'), '7'])
const ours = JSON.parse(readFileSync(join(work, 'ours.json')))
const packets = await parseWithNode(readFileSync(join(work, 'ours.bin')))
check(packets.length === ours.length, `node-mavlink parsed ${packets.length} of our ${ours.length} frames`)
for (let i = 0; i < Math.min(packets.length, ours.length); i++) {
  const p = packets[i], e = ours[i]
  check(p.header.msgid === e.msgid, `frame ${i}: msgid ${p.header.msgid} vs ${e.msgid}`)
  check(p.header.seq === e.seq && p.header.sysid === e.sysid && p.header.compid === e.compid, `frame ${i}: header`)
  check(p.protocol instanceof (e.version === 1 ? MavLinkProtocolV1 : MavLinkProtocolV2), `frame ${i}: version`)
  if (e.signed) {
    check(p.signature && p.signature.matches(KEY), `frame ${i}: our signature rejected by node-mavlink`)
    const b = p.buffer, n = b.length
    const sig = createHash('sha256').update(KEY).update(b.subarray(0, n - 6)).digest().subarray(0, 6)
    check(sig.equals(b.subarray(n - 6)), `frame ${i}: our MAVLink signature differs from Node crypto's SHA-256`)
    signedChecked++
  }
  const data = p.protocol.data(p.payload, REGISTRY[p.header.msgid])
  for (const [k, v] of Object.entries(e.fields)) check(same(data[k], v), `frame ${i} msgid ${e.msgid} field ${k}: node ${data[k]} ours ${v}`)
}
console.log(`ours -> node-mavlink: ${packets.length} frames compared, ${signedChecked} signatures recomputed with node:crypto`)

// ---- 2. node-mavlink -> ours
let seed = 12345
const rnd = () => ((seed = (seed * 1103515245 + 12345) % 2147483648) / 2147483648)
const f32 = x => Math.fround(x)
const frames = [], expect = []
let seq = 0, signTime = 1735689600000, lastSigned = null
function add(msg, fields, { v1 = false, signed = false, corrupt = false } = {}) {
  // node-mavlink's sign() appends the signature but leaves the header as built: the
  // incompat flag 0x01 (covered by the CRC) must be given to the protocol up front.
  const proto = v1 ? new MavLinkProtocolV1(1, 1)
    : new MavLinkProtocolV2(1, 1, signed ? MavLinkProtocolV2.IFLAG_SIGNED : 0)
  let buf = proto.serialize(msg, seq)
  if (signed) buf = proto.sign(buf, 5, KEY, signTime++)  // ms: each signed frame 100 units later
  if (signed) lastSigned = buf
  if (corrupt) buf[buf.length - 3] ^= 0x10
  else expect.push({ msgid: msg.constructor.MSG_ID, version: v1 ? 1 : 2, signed, seq, fields })
  seq = (seq + 1) % 256
  frames.push(buf)
}
for (let i = 0; i < 40; i++) {
  const hb = new minimal.Heartbeat()
  hb.type = 2; hb.autopilot = 12; hb.baseMode = 0x81; hb.customMode = Math.floor(rnd() * 1e6); hb.systemStatus = 4; hb.mavlinkVersion = 3
  add(hb, { type: 2, autopilot: 12, baseMode: 0x81, customMode: hb.customMode, systemStatus: 4, mavlinkVersion: 3 }, { signed: i % 4 === 0 })
  const at = new common.Attitude()
  at.timeBootMs = Math.floor(rnd() * 1e9); at.roll = f32(rnd() - 0.5); at.pitch = f32(rnd() - 0.5); at.yaw = f32(6 * rnd() - 3)
  at.rollspeed = i % 2 ? 0 : f32(rnd()); at.pitchspeed = 0; at.yawspeed = 0
  add(at, { timeBootMs: at.timeBootMs, roll: at.roll, pitch: at.pitch, yaw: at.yaw, rollspeed: at.rollspeed, pitchspeed: 0, yawspeed: 0 },
      { v1: i % 5 === 0 })
  const ds = new common.DistanceSensor()
  ds.timeBootMs = i * 20; ds.minDistance = 10; ds.maxDistance = 1200; ds.currentDistance = Math.floor(rnd() * 1200)
  ds.type = 0; ds.id = 0; ds.orientation = 25; ds.covariance = 255; ds.horizontalFov = 0; ds.verticalFov = 0
  ds.quaternion = [1, 0, 0, 0]; ds.signalQuality = i % 3 ? 0 : 80
  add(ds, { timeBootMs: ds.timeBootMs, minDistance: 10, maxDistance: 1200, currentDistance: ds.currentDistance, orientation: 25,
            covariance: 255, quaternion: [1, 0, 0, 0], signalQuality: ds.signalQuality })
  const al = new common.Altitude()
  al.timeUsec = BigInt(1000000 + i); al.altitudeMonotonic = f32(100 * rnd()); al.altitudeAmsl = f32(200 * rnd())
  al.altitudeLocal = f32(3 * rnd()); al.altitudeRelative = f32(3 * rnd()); al.altitudeTerrain = -1001; al.bottomClearance = f32(2 * rnd())
  add(al, { timeUsec: al.timeUsec.toString(), altitudeMonotonic: al.altitudeMonotonic, altitudeAmsl: al.altitudeAmsl,
            altitudeLocal: al.altitudeLocal, altitudeRelative: al.altitudeRelative, altitudeTerrain: -1001, bottomClearance: al.bottomClearance },
      { corrupt: i % 10 === 9 })
  const v = new common.VisionPositionEstimate()
  v.usec = BigInt(2000000 + i); v.x = f32(rnd()); v.y = f32(rnd()); v.z = f32(-rnd()); v.roll = 0; v.pitch = 0; v.yaw = f32(rnd())
  v.covariance = Array.from({ length: 21 }, (_, k) => (k === 0 && i % 2 ? NaN : f32(k % 5 === 0 ? rnd() : 0))); v.resetCounter = i % 3
  add(v, { usec: v.usec.toString(), x: v.x, y: v.y, z: v.z, yaw: v.yaw, covariance: v.covariance.map(c => Number.isNaN(c) ? 'NaN' : c),
           resetCounter: v.resetCounter })
}
frames.push(Buffer.from(lastSigned))  // a replayed signed frame: boundloc must drop it
writeFileSync(join(work, 'node.bin'), Buffer.concat(frames))
execFileSync(tool, ['decode', join(work, 'node.bin'), join(work, 'node_decoded.json')])
const got = JSON.parse(readFileSync(join(work, 'node_decoded.json')))
check(got.frames.length === expect.length, `boundloc decoded ${got.frames.length} of ${expect.length} valid node-mavlink frames`)
check(got.counters.bad_checksum === 4, `boundloc counted ${got.counters.bad_checksum} bad CRCs, 4 were sent`)
check(got.counters.replayed === 1, `boundloc counted ${got.counters.replayed} replayed frames, 1 was sent`)
for (let i = 0; i < Math.min(got.frames.length, expect.length); i++) {
  const g = got.frames[i], e = expect[i]
  check(g.msgid === e.msgid && g.version === e.version && g.signed === e.signed && g.seq === e.seq, `node frame ${i}: header ${JSON.stringify([g.msgid, g.version, g.signed, g.seq])} vs ${JSON.stringify([e.msgid, e.version, e.signed, e.seq])}`)
  if (e.signed) check(g.signatureVerified === true, `node frame ${i}: node-mavlink's signature not verified by boundloc`)
  for (const [k, v] of Object.entries(e.fields)) check(same(g.fields[k], v), `node frame ${i} msgid ${e.msgid} field ${k}: ours ${g.fields[k]} node ${v}`)
}
console.log(`node-mavlink -> ours: ${got.frames.length} frames compared, ${got.counters.bad_checksum} bad CRC and ${got.counters.replayed} replayed rejected`)

// ---- 3. our signed cooperative frames, HMAC-SHA-256 recomputed with node:crypto
execFileSync(tool, ['coop', join(work, 'coop.bin'), join(work, 'coop.json')])
const coop = JSON.parse(readFileSync(join(work, 'coop.json')))
const cbytes = readFileSync(join(work, 'coop.bin'))
const ckey = Buffer.from(coop.key)
for (const [i, f] of coop.frames.entries()) {
  const b = cbytes.subarray(f.offset, f.offset + f.length), n = b.length
  check(b[0] === 0xB1 && b[1] === 0x0C && (b[16] & 0x80) === 0x80, `coop frame ${i}: magic or signed flag`)
  const ts = b.readUIntLE(n - 12, 6)
  check(String(ts) === f.timestamp && b[n - 13] === 2, `coop frame ${i}: link id ${b[n - 13]} timestamp ${ts} vs ${f.timestamp}`)
  const mac = createHmac('sha256', ckey).update(b.subarray(0, n - 6)).digest().subarray(0, 6)
  check(mac.equals(b.subarray(n - 6)), `coop frame ${i}: signature differs from Node crypto's HMAC-SHA-256`)
}
console.log(`coop: ${coop.frames.length} signed frames, HMAC-SHA-256 recomputed with node:crypto`)
console.log(`mavlink interop: ${checks - failures} passed, ${failures} failed`)
process.exit(failures ? 1 : 0)

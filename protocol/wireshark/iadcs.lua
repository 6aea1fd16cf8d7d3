-- Wireshark dissector for the iADCS-100 host protocol (protocol/SPEC.md): the UDP framing
-- (§3, unit and simulator-control sets), the UART framing (§4, as adcs-hil's capture keeps
-- it: the deframed frame under LINKTYPE_USER0) and the CAN mapping (§5: single frames and
-- ISO-TP, reassembled). Every payload is decoded to named fields with their units; CRCs are
-- checked and a bad one is flagged (expert info, `iadcs.crc.status == 0`).
--
-- Load:  tshark -X lua_script:protocol/wireshark/iadcs.lua -r run/wire.pcapng -O iadcs
--        (or copy both .lua files into Wireshark's personal plugins folder).
-- The message table comes from iadcs_fields.lua next to this file, generated from the
-- iadcs-protocol crate (protocol/tests/wireshark.rs fails when it is stale).
-- Preferences: iadcs.unit_port, iadcs.control_port (UDP, default 47000/47001; datagrams on
-- other ports are found by a heuristic), iadcs.unit_address, iadcs.obc_address (CAN, 0x30/0xF1).

local script = debug.getinfo(1, "S").source:sub(2)
local here = script:match("^(.*[/\\])") or "./"
local T = dofile(here .. "iadcs_fields.lua")

local iadcs = Proto("iadcs", "iADCS-100 host protocol")
local iadcs_udp = Proto("iadcs_udp", "iADCS-100 over UDP")
local iadcs_uart = Proto("iadcs_uart", "iADCS-100 over UART")
local iadcs_can = Proto("iadcs_can", "iADCS-100 over CAN")

local KINDS = { [0] = "Request", [1] = "Response", [2] = "Error", [3] = "Telemetry" }
local CRC_STATUS = { [0] = "Bad", [1] = "Good" }
local PCI = { [0] = "Single frame", [1] = "First frame", [2] = "Consecutive frame", [3] = "Flow control" }
local FLOW = { [0] = "Continue", [1] = "Wait", [2] = "Overflow" }

local F = {
    set = ProtoField.string("iadcs.set", "Message set"),
    kind = ProtoField.uint8("iadcs.kind", "Kind", base.DEC, KINDS),
    group = ProtoField.uint8("iadcs.group", "Group", base.HEX),
    cmd = ProtoField.uint8("iadcs.cmd", "Cmd", base.HEX),
    id = ProtoField.uint16("iadcs.id", "Command ID", base.HEX),
    command = ProtoField.string("iadcs.command", "Command"),
    payload_len = ProtoField.uint16("iadcs.payload_len", "Payload length", base.DEC),
    payload = ProtoField.none("iadcs.payload", "Payload"),
    crc32c = ProtoField.uint32("iadcs.crc32c", "CRC-32C", base.HEX),
    crc16 = ProtoField.uint16("iadcs.crc16", "CRC-16/CCITT-FALSE", base.HEX),
    crc_status = ProtoField.uint8("iadcs.crc.status", "CRC status", base.DEC, CRC_STATUS),
    udp_version = ProtoField.uint8("iadcs.udp.version", "Version", base.DEC),
    udp_flags = ProtoField.uint8("iadcs.udp.flags", "Flags", base.HEX),
    udp_sim = ProtoField.bool("iadcs.udp.sim", "SIM (simulator-control set)", 8, nil, 0x04),
    udp_seq = ProtoField.uint16("iadcs.udp.seq", "Sequence", base.DEC),
    udp_time = ProtoField.uint64("iadcs.udp.sim_time_ns", "Simulation time (ns)", base.DEC),
    uart_flags = ProtoField.uint8("iadcs.uart.flags", "Flags", base.HEX),
    can_priority = ProtoField.uint8("iadcs.can.priority", "Priority", base.DEC),
    can_node = ProtoField.uint8("iadcs.can.node", "Unit node address", base.HEX),
    isotp_target = ProtoField.uint8("iadcs.isotp.target", "ISO-TP target address", base.HEX),
    isotp_source = ProtoField.uint8("iadcs.isotp.source", "ISO-TP source address", base.HEX),
    isotp_pci = ProtoField.uint8("iadcs.isotp.pci", "ISO-TP frame", base.DEC, PCI),
    isotp_len = ProtoField.uint32("iadcs.isotp.length", "ISO-TP message length", base.DEC),
    isotp_sn = ProtoField.uint8("iadcs.isotp.sn", "ISO-TP sequence number", base.DEC),
    isotp_fs = ProtoField.uint8("iadcs.isotp.flow_status", "Flow status", base.DEC, FLOW),
    isotp_bs = ProtoField.uint8("iadcs.isotp.block_size", "Block size", base.DEC),
    isotp_stmin = ProtoField.uint8("iadcs.isotp.st_min", "STmin", base.HEX),
    isotp_done = ProtoField.framenum("iadcs.isotp.reassembled_in", "Reassembled in"),
}

local E = {
    bad_crc = ProtoExpert.new("iadcs.bad_crc", "Bad CRC", expert.group.CHECKSUM, expert.severity.ERROR),
    bad_length = ProtoExpert.new("iadcs.bad_length", "Payload length is not the command's",
        expert.group.MALFORMED, expert.severity.ERROR),
    truncated = ProtoExpert.new("iadcs.truncated", "Frame too short", expert.group.MALFORMED,
        expert.severity.ERROR),
    unknown = ProtoExpert.new("iadcs.unknown_command", "Command ID not in the set",
        expert.group.UNDECODED, expert.severity.WARN),
    bad_header = ProtoExpert.new("iadcs.bad_header", "Bad version, flags or kind",
        expert.group.MALFORMED, expert.severity.ERROR),
    out_of_range = ProtoExpert.new("iadcs.out_of_range", "Value out of range (undefined enum value, NaN)",
        expert.group.MALFORMED, expert.severity.WARN),
    isotp_order = ProtoExpert.new("iadcs.isotp.out_of_order", "ISO-TP frame out of sequence",
        expert.group.SEQUENCE, expert.severity.WARN),
}

-- ------------------------------------------------------------------ payload fields, generated

local function snake(name)
    local s = name:gsub("(%l)(%u)", "%1_%2"):gsub("(%d)(%u)", "%1_%2")
    return s:lower()
end

local PRIM = {
    u8 = { size = 1, pf = ProtoField.uint8 }, i8 = { size = 1, pf = ProtoField.int8 },
    u16 = { size = 2, pf = ProtoField.uint16 }, i16 = { size = 2, pf = ProtoField.int16 },
    u32 = { size = 4, pf = ProtoField.uint32 }, i32 = { size = 4, pf = ProtoField.int32 },
    u64 = { size = 8, pf = ProtoField.uint64 }, f32 = { size = 4, pf = ProtoField.float },
}

local function size_of(ty)
    if PRIM[ty] then return PRIM[ty].size end
    if T.enums[ty] then return 1 end
    return T.types[ty].size
end

-- One ProtoField per (payload type, field): `iadcs.sensor_tm.gyro1_mdps`. An array field's
-- elements are occurrences of its one field.
local PF = {}
for tname, t in pairs(T.types) do
    PF[tname] = {}
    for _, f in ipairs(t.fields) do
        local abbr = "iadcs." .. snake(tname) .. "." .. f.name
        local label = f.name .. (f.unit ~= "" and (" (" .. f.unit .. ")") or "")
        local pf
        if PRIM[f.ty] then
            if f.ty == "f32" then
                -- The f32 widened exactly to a double: tshark prints doubles with 15 digits
                -- (floats with 6), enough to give back the f32 that was on the wire.
                pf = ProtoField.double(abbr, label, f.doc)
            else
                pf = PRIM[f.ty].pf(abbr, label, base.DEC, nil, nil, f.doc)
            end
        elseif T.enums[f.ty] then
            pf = ProtoField.uint8(abbr, label, base.HEX, T.enums[f.ty], nil, f.doc)
        else
            pf = ProtoField.none(abbr, label, f.doc)
        end
        PF[tname][f.name] = pf
        F[abbr] = pf
    end
end

local fields = {}
for _, pf in pairs(F) do fields[#fields + 1] = pf end
iadcs.fields = fields
iadcs.experts = { E.bad_crc, E.bad_length, E.truncated, E.unknown, E.bad_header, E.out_of_range, E.isotp_order }

iadcs.prefs.unit_port = Pref.uint("Unit UDP port", 47000, "The unit's UDP port")
iadcs.prefs.control_port = Pref.uint("Control UDP port", 47001, "The simulator-control UDP port")
iadcs.prefs.unit_address = Pref.uint("Unit CAN node address", 0x30, "The unit's CAN node address")
iadcs.prefs.obc_address = Pref.uint("OBC CAN node address", 0xF1, "The OBC's CAN node address")

local function num_text(ty, r)
    if ty == "f32" then return string.format("%.7g", r:float()) end
    if ty == "u64" then return tostring(r:uint64()) end
    if ty == "i8" or ty == "i16" or ty == "i32" then return tostring(r:int()) end
    return tostring(r:uint())
end

-- Decodes `tname`'s fields from `tvb` at `off` into `tree`; returns the offset after them.
local function add_struct(tvb, pinfo, tree, tname, off)
    for _, f in ipairs(T.types[tname].fields) do
        local pf = PF[tname][f.name]
        local es = size_of(f.ty)
        for i = 0, f.count - 1 do
            local r = tvb(off, es)
            local name = f.count > 1 and string.format("%s[%d]", f.name, i) or f.name
            local unit = f.unit ~= "" and (" " .. f.unit) or ""
            if f.ty == "f32" then
                local v = r:float()
                local item = tree:add(pf, r, v)
                item:set_text(name .. ": " .. num_text(f.ty, r) .. unit)
                if v ~= v or v == math.huge or v == -math.huge then
                    item:add_proto_expert_info(E.out_of_range)
                end
            elseif PRIM[f.ty] then
                local item = tree:add(pf, r)
                item:set_text(name .. ": " .. num_text(f.ty, r) .. unit)
            elseif T.enums[f.ty] then
                local v = r:uint()
                local item = tree:add(pf, r)
                local vname = T.enums[f.ty][v]
                item:set_text(string.format("%s: %s (0x%02X)", name, vname or "undefined", v))
                if not vname then item:add_proto_expert_info(E.out_of_range) end
            else
                local sub = tree:add(pf, r)
                sub:set_text(name .. " (" .. f.ty .. ")")
                add_struct(tvb, pinfo, sub, f.ty, off)
            end
            off = off + es
        end
    end
    return off
end

-- ------------------------------------------------------------------------------ messages

local function payload_type(op, kind)
    if kind == 2 then return T.error_reply end
    if kind == 0 then return op.request end
    return op.response
end

-- Adds a message of set `set_name` ("unit" or "sim") and `kind` to `tree` and the Info column:
-- its group and cmd (ranges `group_r`, `cmd_r`), command name, and the payload of
-- `payload_len` bytes at `payload_off` in `tvb`, field by field. `pad_ok`: the payload may be
-- followed by padding (CAN FD single frames); otherwise its length must be the command's.
local function add_message(tvb, pinfo, tree, set_name, kind, group_r, cmd_r, payload_off, payload_len, pad_ok)
    local set = set_name == "sim" and T.sim or T.unit
    local group, cmd = group_r:uint(), cmd_r:uint()
    local id = group * 256 + cmd
    tree:add(F.set, set_name)
    tree:add(F.group, group_r)
    tree:add(F.cmd, cmd_r)
    tree:add(F.id, id):set_generated()
    local op = set[id]
    local info = (KINDS[kind] or ("kind " .. kind)) .. " "
    if not op then
        local it = tree:add(F.command, string.format("unknown %02X %02X", group, cmd))
        it:add_proto_expert_info(E.unknown)
        pinfo.cols.info:append(info .. string.format("unknown command %02X %02X", group, cmd))
        return
    end
    tree:add(F.command, op.name):set_generated()
    pinfo.cols.info:append(info .. op.name)
    local pty = payload_type(op, kind)
    local want = pty and T.types[pty].size or 0
    local lit = tree:add(F.payload_len, payload_len):set_generated()
    -- CAN FD single frames are padded to a valid FD length: the payload is the front.
    if payload_len ~= want and not (pad_ok and payload_len > want) then
        lit:add_proto_expert_info(E.bad_length, string.format("%d bytes, %s %s takes %d",
            payload_len, KINDS[kind] or "?", op.name, want))
        return
    end
    if pty then
        local sub = tree:add(F.payload, tvb(payload_off, want))
        sub:set_text(pty .. " (" .. want .. " bytes)")
        add_struct(tvb, pinfo, sub, pty, payload_off)
    end
end

-- ---------------------------------------------------------------------------------- CRCs

local CRC32C = {}
for i = 0, 255 do
    local c = i
    for _ = 1, 8 do
        if bit32.band(c, 1) == 1 then c = bit32.bxor(bit32.rshift(c, 1), 0x82F63B78)
        else c = bit32.rshift(c, 1) end
    end
    CRC32C[i] = c
end

-- CRC-32C (Castagnoli, reflected, init and xorout FFFFFFFF) of tvb bytes [off, off+len).
local function crc32c(tvb, off, len)
    local c = 0xFFFFFFFF
    local b = tvb:bytes(off, len)
    for i = 0, len - 1 do
        c = bit32.bxor(CRC32C[bit32.band(bit32.bxor(c, b:get_index(i)), 0xFF)], bit32.rshift(c, 8))
    end
    return bit32.bxor(c, 0xFFFFFFFF)
end

-- CRC-16/CCITT-FALSE (poly 1021, init FFFF, not reflected, xorout 0).
local function crc16(tvb, off, len)
    local c = 0xFFFF
    local b = tvb:bytes(off, len)
    for i = 0, len - 1 do
        c = bit32.bxor(c, bit32.lshift(b:get_index(i), 8))
        for _ = 1, 8 do
            if bit32.band(c, 0x8000) ~= 0 then c = bit32.band(bit32.bxor(bit32.lshift(c, 1), 0x1021), 0xFFFF)
            else c = bit32.band(bit32.lshift(c, 1), 0xFFFF) end
        end
    end
    return c
end

local function add_crc(tree, field, r, want)
    local have = r:uint()
    local it = tree:add(field, r)
    local good = have == want
    tree:add(F.crc_status, good and 1 or 0):set_generated()
    if not good then
        it:add_proto_expert_info(E.bad_crc, string.format("Bad CRC 0x%X (computed 0x%X)", have, want))
    end
    return good
end

-- ----------------------------------------------------------------------------------- UDP

local function dissect_udp(tvb, pinfo, tree)
    local len = tvb:len()
    pinfo.cols.protocol = "iADCS"
    pinfo.cols.info = ""
    local root = tree:add(iadcs, tvb(), "iADCS-100, UDP framing")
    if len < 20 then
        root:add_proto_expert_info(E.truncated, "Shorter than the 20-byte UDP frame header")
        pinfo.cols.info = "truncated"
        return len
    end
    local n = tvb(14, 2):uint()
    root:add(F.udp_version, tvb(0, 1))
    local flags = tvb(1, 1):uint()
    local fl = root:add(F.udp_flags, tvb(1, 1))
    fl:add(F.udp_sim, tvb(1, 1))
    root:add(F.kind, tvb(1, 1), bit32.band(flags, 3))
    root:add(F.udp_seq, tvb(2, 2))
    root:add(F.udp_time, tvb(4, 8))
    if 20 + n ~= len then
        root:add_proto_expert_info(E.bad_length, string.format("Header length %d, datagram %d (needs %d)", n, len, 20 + n))
        pinfo.cols.info = "length mismatch"
        return len
    end
    local good = add_crc(root, F.crc32c, tvb(16 + n, 4), crc32c(tvb, 0, 16 + n))
    if tvb(0, 1):uint() ~= 1 or bit32.band(flags, 0xF8) ~= 0 then
        root:add_proto_expert_info(E.bad_header)
    end
    local sim = bit32.band(flags, 4) ~= 0
    add_message(tvb, pinfo, root, sim and "sim" or "unit", bit32.band(flags, 3), tvb(12, 1), tvb(13, 1), 16, n, false)
    pinfo.cols.info:append(string.format(" seq=%d", tvb(2, 2):uint()))
    if not good then pinfo.cols.info:append(" [BAD CRC]") end
    return len
end

iadcs_udp.dissector = dissect_udp

local function udp_heuristic(tvb, pinfo, tree)
    local len = tvb:len()
    if len < 20 or len > 276 then return false end
    if tvb(0, 1):uint() ~= 1 or bit32.band(tvb(1, 1):uint(), 0xF8) ~= 0 then return false end
    if 20 + tvb(14, 2):uint() ~= len then return false end
    dissect_udp(tvb, pinfo, tree)
    return true
end
iadcs_udp:register_heuristic("udp", udp_heuristic)

local registered = {}
local function register_ports()
    local t = DissectorTable.get("udp.port")
    for _, port in ipairs(registered) do t:remove(port, iadcs_udp) end
    registered = { iadcs.prefs.unit_port, iadcs.prefs.control_port }
    for _, port in ipairs(registered) do t:add(port, iadcs_udp) end
end
function iadcs.prefs_changed() register_ports() end
register_ports()

-- ---------------------------------------------------------------------------------- UART

local function dissect_uart(tvb, pinfo, tree)
    local len = tvb:len()
    pinfo.cols.protocol = "iADCS"
    pinfo.cols.info = ""
    local root = tree:add(iadcs, tvb(), "iADCS-100, UART frame (deframed)")
    if len < 5 then
        root:add_proto_expert_info(E.truncated, "Shorter than flags, group, cmd and CRC")
        pinfo.cols.info = "truncated"
        return len
    end
    local n = len - 5
    local flags = tvb(0, 1):uint()
    root:add(F.uart_flags, tvb(0, 1))
    root:add(F.kind, tvb(0, 1), bit32.band(flags, 3))
    local good = add_crc(root, F.crc16, tvb(3 + n, 2), crc16(tvb, 0, 3 + n))
    if bit32.band(flags, 0xFC) ~= 0 then root:add_proto_expert_info(E.bad_header) end
    add_message(tvb, pinfo, root, "unit", bit32.band(flags, 3), tvb(1, 1), tvb(2, 1), 3, n, false)
    if not good then pinfo.cols.info:append(" [BAD CRC]") end
    return len
end

iadcs_uart.dissector = dissect_uart
DissectorTable.get("wtap_encap"):add(wtap_encaps.USER0, iadcs_uart)

-- ----------------------------------------------------------------------------------- CAN

local can_id_f = Field.new("can.id")
local can_xtd_f = Field.new("can.flags.xtd")

-- A transport-independent message (kind | group | cmd | payload, §2) in `tvb`.
local function add_unit_message(tvb, pinfo, tree)
    if tvb:len() < 3 then
        tree:add_proto_expert_info(E.truncated, "ISO-TP message shorter than kind, group, cmd")
        return
    end
    local kind = tvb(0, 1):uint()
    tree:add(F.kind, tvb(0, 1))
    if kind > 3 then tree:add_proto_expert_info(E.bad_header, "Kind byte above 3") end
    add_message(tvb, pinfo, tree, "unit", kind, tvb(1, 1), tvb(2, 1), 3, tvb:len() - 3, false)
end

-- ISO-TP reassembly, per channel (CAN id), on the first pass in frame order; `done[frame]` is
-- the whole message completed by that frame, `part[frame]` the frame that completed a
-- segment's message.
local rx = {}
local done = {}
local part = {}

function iadcs_can.init()
    rx, done, part = {}, {}, {}
end

local function isotp(tvb, pinfo, root, canid)
    local len = tvb:len()
    if len < 1 then
        root:add_proto_expert_info(E.truncated)
        return
    end
    local pci = tvb(0, 1):uint()
    local ty = bit32.rshift(pci, 4)
    root:add(F.isotp_pci, tvb(0, 1), ty)
    local first = not pinfo.visited
    if ty == 0 then
        local n, off = bit32.band(pci, 0xF), 1
        if n == 0 and len >= 2 then n, off = tvb(1, 1):uint(), 2 end
        root:add(F.isotp_len, tvb(0, off), n)
        if off + n > len then
            root:add_proto_expert_info(E.truncated)
            return
        end
        pinfo.cols.info:append("ISO-TP SF: ")
        add_unit_message(tvb(off, n):tvb(), pinfo, root)
        return
    elseif ty == 1 then
        local total, off = bit32.band(pci, 0xF) * 256 + tvb(1, 1):uint(), 2
        if total == 0 and len >= 6 then total, off = tvb(2, 4):uint(), 6 end
        root:add(F.isotp_len, tvb(0, off), total)
        if first then
            rx[canid] = { total = total, sn = 1, buf = tvb(off, len - off):bytes(), frames = { pinfo.number } }
        end
        pinfo.cols.info:append(string.format("ISO-TP FF, %d bytes", total))
    elseif ty == 2 then
        local sn = bit32.band(pci, 0xF)
        root:add(F.isotp_sn, tvb(0, 1), sn)
        pinfo.cols.info:append(string.format("ISO-TP CF %d", sn))
        if first then
            local s = rx[canid]
            if not s or s.sn ~= sn then
                rx[canid] = nil
                part[pinfo.number] = -1
            else
                s.buf:append(tvb(1, len - 1):bytes())
                s.sn = (s.sn + 1) % 16
                s.frames[#s.frames + 1] = pinfo.number
                if s.buf:len() >= s.total then
                    done[pinfo.number] = s.buf:subset(0, s.total)
                    for _, fr in ipairs(s.frames) do part[fr] = pinfo.number end
                    rx[canid] = nil
                end
            end
        end
        if part[pinfo.number] == -1 then root:add_proto_expert_info(E.isotp_order) end
    elseif ty == 3 then
        root:add(F.isotp_fs, tvb(0, 1), bit32.band(pci, 0xF))
        if len >= 3 then
            root:add(F.isotp_bs, tvb(1, 1))
            root:add(F.isotp_stmin, tvb(2, 1))
        else
            root:add_proto_expert_info(E.truncated, "Flow control shorter than 3 bytes")
        end
        pinfo.cols.info:append("ISO-TP FC " .. (FLOW[bit32.band(pci, 0xF)] or "?"))
        return
    else
        root:add_proto_expert_info(E.bad_header, "Undefined ISO-TP PCI type")
        return
    end
    local whole = part[pinfo.number]
    if whole and whole > 0 then root:add(F.isotp_done, whole):set_generated() end
    local msg = done[pinfo.number]
    if msg then
        local mtvb = msg:tvb("ISO-TP message")
        local sub = root:add(iadcs, mtvb(), "ISO-TP message (" .. msg:len() .. " bytes)")
        pinfo.cols.info:append(": ")
        add_unit_message(mtvb, pinfo, sub)
    end
end

local function add_message_can(tvb, idb, pinfo, root, kind)
    -- FD frames are padded to a valid FD length (SPEC §5.1); classic frames are exact.
    local fd = tvb:len() > 8
    if tvb:len() == 0 then
        add_message(idb, pinfo, root, "unit", kind, idb(0, 1), idb(1, 1), 2, 0, false)
    else
        local all = tvb:bytes()
        local joined = ByteArray.new(string.format("%02x %02x", idb(0, 1):uint(), idb(1, 1):uint()))
        joined:append(all)
        local jt = joined:tvb("iADCS message")
        add_message(jt, pinfo, root, "unit", kind, jt(0, 1), jt(1, 1), 2, all:len(), fd)
    end
end

local function can_heuristic(tvb, pinfo, tree)
    local idf, xtd = can_id_f(), can_xtd_f()
    if not idf or not xtd or not xtd.value then return false end
    local id = idf.value
    local unit, obc = iadcs.prefs.unit_address, iadcs.prefs.obc_address
    local pf = bit32.band(bit32.rshift(id, 16), 0xFF)
    local target = bit32.band(bit32.rshift(id, 8), 0xFF)
    local source = bit32.band(id, 0xFF)
    local is_isotp = pf == 0xDA and ((target == unit and source == obc) or (target == obc and source == unit))
    local is_single = not is_isotp and pf ~= 0xDA and pf ~= 0xDB and source == unit
    if not (is_isotp or is_single) then return false end
    pinfo.cols.protocol = "iADCS"
    pinfo.cols.info = ""
    local root = tree:add(iadcs, tvb(), "iADCS-100, CAN " .. (is_isotp and "ISO-TP" or "single frame"))
    if is_isotp then
        root:add(F.can_priority, bit32.rshift(id, 26)):set_generated()
        root:add(F.isotp_target, target):set_generated()
        root:add(F.isotp_source, source):set_generated()
        isotp(tvb, pinfo, root, id)
        return true
    end
    local kind = bit32.band(bit32.rshift(id, 24), 3)
    root:add(F.can_priority, bit32.rshift(id, 26)):set_generated()
    root:add(F.kind, kind):set_generated()
    root:add(F.can_node, source):set_generated()
    -- The id's group and cmd bytes, as a tvb the items can point at.
    local idb = ByteArray.new(string.format("%02x %02x", pf, target)):tvb("CAN identifier")
    add_message_can(tvb, idb, pinfo, root, kind)
    return true
end

iadcs_can:register_heuristic("can", can_heuristic)

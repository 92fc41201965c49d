//! A rosbag2's files and the messages in them, in the order they were recorded: MCAP (its
//! chunks zstd, lz4 or uncompressed; read by the `mcap` crate, streamed from the file) and
//! sqlite3 (`.db3`, read by `rusqlite`, by row id). rosbag2's own zstd compression, of whole
//! files or of each message, is undone here. Messages are raw CDR bytes with their topic;
//! decoding them is `messages.rs`' job.

use std::collections::{BTreeMap, VecDeque};
use std::fs::File;
use std::io::Read;
use std::path::{Path, PathBuf};

use mcap::sans_io::linear_reader::{LinearReadEvent, LinearReader, LinearReaderOptions};
use serde::Deserialize;

use super::BagError;

/// The storage plugin a bag was written with.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum StorageKind {
    Mcap,
    Sqlite3,
}

/// A topic as the bag declares it.
#[derive(Clone, Debug, PartialEq, Eq, serde::Serialize)]
pub struct Topic {
    pub name: String,
    #[serde(rename = "type")]
    pub type_name: String,
    /// `cdr` for ROS 2 messages.
    #[serde(skip)]
    pub encoding: String,
    /// Messages seen on it (all of them once a full pass has run).
    pub messages: u64,
}

/// rosbag2's own compression (`ros2 bag record --compression-mode`), zstd its only format.
/// It is separate from an MCAP's chunk compression, which any MCAP file may have.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Compression {
    None,
    /// Each file compressed whole once it was closed (`bag_0.db3.zstd`).
    File,
    /// Each message's bytes compressed on their own.
    Message,
}

/// A rosbag2 to read: the files in their order.
#[derive(Clone, Debug)]
pub struct Bag {
    pub path: PathBuf,
    pub kind: StorageKind,
    pub compression: Compression,
    pub files: Vec<PathBuf>,
}

/// One message: its topic (an index into [`Messages::topics`]), its index among that topic's
/// messages (from 0, for error messages) and its bytes. Its stamp is the header's, in the bytes.
#[derive(Clone, Debug)]
pub struct RawMessage {
    pub topic: usize,
    pub index: u64,
    pub data: Vec<u8>,
}

/// Bytes: the longest MCAP record read. Real scans are kilobytes and chunks megabytes; a
/// length beyond this is a corrupt file, refused before it is allocated.
const RECORD_LIMIT: usize = 1 << 28;

/// Rows fetched from a `.db3` at a time.
const SQLITE_BATCH: usize = 512;

/// metadata.yaml, as far as a reader needs it.
#[derive(Deserialize)]
struct Metadata {
    rosbag2_bagfile_information: BagInfo,
}

#[derive(Deserialize)]
struct BagInfo {
    storage_identifier: String,
    relative_file_paths: Vec<String>,
    #[serde(default)]
    compression_format: String,
    #[serde(default)]
    compression_mode: String,
}

/// How a bag file alone is stored, by its name: `.db3` or `.mcap`, either maybe compressed
/// whole (`.db3.zstd`); none for another name.
pub fn file_storage(path: &Path) -> Option<(StorageKind, Compression)> {
    let (stored, compression) = match path.extension() {
        Some(e) if e == "zstd" => (path.with_extension(""), Compression::File),
        _ => (path.to_owned(), Compression::None),
    };
    let kind = match stored.extension()?.to_str()? {
        "db3" => StorageKind::Sqlite3,
        "mcap" => StorageKind::Mcap,
        _ => return None,
    };
    Some((kind, compression))
}

impl Bag {
    /// A rosbag2 folder or its metadata.yaml (which names the files), or one `.mcap` or `.db3`
    /// file.
    pub fn open(path: &Path) -> Result<Bag, BagError> {
        let folder = match path.parent() {
            Some(parent) if path.file_name().is_some_and(|n| n == "metadata.yaml") => parent,
            _ => path,
        };
        if !folder.is_dir() {
            let (kind, compression) =
                file_storage(path).unwrap_or((StorageKind::Mcap, Compression::None));
            return Ok(Bag {
                path: path.to_owned(),
                kind,
                compression,
                files: vec![path.to_owned()],
            });
        }
        let yaml_path = folder.join("metadata.yaml");
        let text = std::fs::read_to_string(&yaml_path).map_err(|source| BagError::Io {
            path: yaml_path.clone(),
            source: std::io::Error::new(
                source.kind(),
                format!("{source} (a rosbag2 folder has its metadata.yaml)"),
            ),
        })?;
        let metadata: Metadata = serde_norway::from_str(&text).map_err(|e| BagError::Metadata {
            path: yaml_path.clone(),
            line: e.location().map(|l| l.line()),
            message: e.to_string(),
        })?;
        let info = metadata.rosbag2_bagfile_information;
        let bad = |message: String| BagError::Metadata {
            path: yaml_path.clone(),
            line: None,
            message,
        };
        // rosbag2 writes the mode in capitals and reads it in any case; `rosbags` writes it
        // in lower case.
        let compression = match info.compression_mode.to_ascii_uppercase().as_str() {
            "" | "NONE" => Compression::None,
            "FILE" => Compression::File,
            "MESSAGE" => Compression::Message,
            other => {
                return Err(bad(format!(
                    "rosbag2_bagfile_information.compression_mode = {other}: expected none, \
                     file or message"
                )))
            }
        };
        if compression != Compression::None && info.compression_format != "zstd" {
            return Err(bad(format!(
                "rosbag2_bagfile_information.compression_format = {:?}: rosbag2 compresses \
                 with zstd only",
                info.compression_format
            )));
        }
        let kind = match info.storage_identifier.as_str() {
            "mcap" => StorageKind::Mcap,
            "sqlite3" => StorageKind::Sqlite3,
            other => {
                return Err(bad(format!(
                    "rosbag2_bagfile_information.storage_identifier = {other}: expected mcap or \
                     sqlite3"
                )))
            }
        };
        if info.relative_file_paths.is_empty() {
            return Err(bad(
                "rosbag2_bagfile_information.relative_file_paths is empty".into(),
            ));
        }
        let files = (info.relative_file_paths.iter())
            .map(|f| folder.join(f))
            .collect();
        Ok(Bag {
            path: path.to_owned(),
            kind,
            compression,
            files,
        })
    }

    /// The messages of every file in turn, of the topics `wanted` accepts (by name).
    pub fn messages(&self, wanted: Option<&str>) -> Messages {
        Messages {
            kind: self.kind,
            compression: self.compression,
            files: self.files.iter().cloned().collect(),
            current: None,
            unpacked: None,
            wanted: wanted.map(str::to_owned),
            topics: Vec::new(),
            last: None,
        }
    }
}

/// The messages of a bag's files in recording order; also learns the topics as it goes.
pub struct Messages {
    kind: StorageKind,
    compression: Compression,
    files: VecDeque<PathBuf>,
    current: Option<FileMessages>,
    /// A file compressed whole, unpacked: it lives while it is read.
    unpacked: Option<tempfile::TempPath>,
    /// Only this topic's messages are returned; all are, without it.
    wanted: Option<String>,
    /// Every topic seen so far, in order of first appearance, its count of messages so far.
    pub topics: Vec<Topic>,
    /// The last message returned, for an error after it.
    last: Option<(usize, u64)>,
}

enum FileMessages {
    Mcap(McapFile),
    Sqlite(SqliteFile),
}

impl FileMessages {
    /// The file, as the bag names it.
    fn path(&self) -> &Path {
        match self {
            FileMessages::Mcap(file) => &file.path,
            FileMessages::Sqlite(file) => &file.path,
        }
    }
}

impl Messages {
    /// The topic's index, added if new.
    fn topic_index(&mut self, name: &str, type_name: &str, encoding: &str) -> usize {
        if let Some(i) = self.topics.iter().position(|t| t.name == name) {
            return i;
        }
        self.topics.push(Topic {
            name: name.to_owned(),
            type_name: type_name.to_owned(),
            encoding: encoding.to_owned(),
            messages: 0,
        });
        self.topics.len() - 1
    }

    fn is_wanted(&self, topic: usize) -> bool {
        (self.wanted.as_ref()).is_none_or(|w| *w == self.topics[topic].name)
    }

    /// A storage error at `path`, placed after the last message returned.
    fn storage_error(&self, path: &Path, message: String) -> BagError {
        BagError::Storage {
            path: path.to_owned(),
            after: (self.last).map(|(t, i)| (self.topics[t].name.clone(), i)),
            message,
        }
    }

    fn open_next(&mut self) -> Option<Result<(), BagError>> {
        let path = self.files.pop_front()?;
        self.unpacked = None;
        if self.compression == Compression::File {
            match unpack(&path) {
                Ok(unpacked) => self.unpacked = Some(unpacked),
                Err(e) => return Some(Err(self.storage_error(&path, e))),
            }
        }
        let read_from = self.unpacked.as_deref().unwrap_or(&path).to_owned();
        let opened = match self.kind {
            StorageKind::Mcap => McapFile::open(&path, &read_from).map(FileMessages::Mcap),
            StorageKind::Sqlite3 => {
                SqliteFile::open(&path, &read_from, self).map(FileMessages::Sqlite)
            }
        };
        Some(opened.map(|file| self.current = Some(file)))
    }
}

/// A file compressed whole with zstd, unpacked to a temporary file (sqlite reads files only).
fn unpack(path: &Path) -> Result<tempfile::TempPath, String> {
    let input = File::open(path).map_err(|e| e.to_string())?;
    let mut decoder = zstd::stream::read::Decoder::new(input).map_err(|e| format!("zstd: {e}"))?;
    let mut unpacked = tempfile::NamedTempFile::new()
        .map_err(|e| format!("a temporary file to unpack it into: {e}"))?;
    std::io::copy(&mut decoder, &mut unpacked).map_err(|e| format!("unpacking its zstd: {e}"))?;
    Ok(unpacked.into_temp_path())
}

/// One message's bytes compressed with zstd, unpacked; no longer than the longest record.
fn unpack_message(data: &[u8]) -> Result<Vec<u8>, String> {
    let decoder = zstd::stream::read::Decoder::with_buffer(data)
        .map_err(|e| format!("its zstd compression: {e}"))?;
    let mut unpacked = Vec::new();
    (decoder.take(RECORD_LIMIT as u64 + 1))
        .read_to_end(&mut unpacked)
        .map_err(|e| format!("its zstd compression: {e}"))?;
    if unpacked.len() > RECORD_LIMIT {
        return Err(format!(
            "its zstd compression unpacks to more than {RECORD_LIMIT} bytes"
        ));
    }
    Ok(unpacked)
}

impl Iterator for Messages {
    type Item = Result<RawMessage, BagError>;

    fn next(&mut self) -> Option<Self::Item> {
        loop {
            let mut current = match self.current.take() {
                Some(current) => current,
                None => match self.open_next()? {
                    Ok(()) => continue,
                    Err(e) => return Some(Err(e)),
                },
            };
            let next = match &mut current {
                FileMessages::Mcap(file) => file.next(self),
                FileMessages::Sqlite(file) => file.next(self),
            };
            match next {
                Some(Ok((topic, data))) => {
                    let count = &mut self.topics[topic].messages;
                    let index = *count;
                    *count += 1;
                    if !self.is_wanted(topic) {
                        self.current = Some(current);
                        continue;
                    }
                    self.last = Some((topic, index));
                    let data = match self.compression {
                        Compression::Message => match unpack_message(&data) {
                            Ok(data) => data,
                            Err(message) => {
                                self.files.clear();
                                return Some(Err(BagError::Message {
                                    path: current.path().to_owned(),
                                    topic: self.topics[topic].name.clone(),
                                    index,
                                    message,
                                }));
                            }
                        },
                        Compression::None | Compression::File => data,
                    };
                    self.current = Some(current);
                    return Some(Ok(RawMessage { topic, index, data }));
                }
                Some(Err(e)) => {
                    self.files.clear();
                    return Some(Err(e));
                }
                None => continue,
            }
        }
    }
}

/// One MCAP file, streamed record by record: the `mcap` crate frames the file's records and
/// hands over each chunk whole, whose records are read here. The crate's own chunk reader
/// underflows (a panic in debug builds, a runaway count in release) on a record longer than
/// its chunk, which fuzzing found.
struct McapFile {
    path: PathBuf,
    file: File,
    reader: LinearReader,
    /// Schema id → its name (the message type).
    schemas: BTreeMap<u16, String>,
    /// Channel id → topic index.
    channels: BTreeMap<u16, usize>,
    /// The records of the chunk being read, and where the next one starts.
    chunk: Vec<u8>,
    at: usize,
}

impl McapFile {
    /// The file the bag names `path`, read from `read_from` (itself, or its unpacked copy).
    fn open(path: &Path, read_from: &Path) -> Result<McapFile, BagError> {
        let file = File::open(read_from).map_err(|source| BagError::Io {
            path: path.to_owned(),
            source,
        })?;
        // No record is longer than its file: a corrupt length is refused before the reader
        // grows its buffer to it.
        let file_len = (file.metadata()).map_or(u64::MAX, |m| m.len());
        let limit = usize::try_from(file_len).map_or(RECORD_LIMIT, |len| len.min(RECORD_LIMIT));
        let options = LinearReaderOptions::default()
            .with_record_length_limit(limit)
            .with_emit_chunks(true);
        Ok(McapFile {
            path: path.to_owned(),
            file,
            reader: LinearReader::new_with_options(options),
            schemas: BTreeMap::new(),
            channels: BTreeMap::new(),
            chunk: Vec::new(),
            at: 0,
        })
    }

    /// The next record's opcode and body: from the chunk being read, else from the file (a
    /// chunk is decompressed and its first record taken). None at the end of the file.
    fn next_record(&mut self) -> Option<Result<(u8, Vec<u8>), String>> {
        loop {
            if self.at < self.chunk.len() {
                let mut f = Fields(&self.chunk[self.at..]);
                let record = (f.take(1).map(|op| op[0]))
                    .and_then(|op| Ok((op, f.u64()?)))
                    .and_then(|(op, len)| {
                        Ok((op, f.take(usize::try_from(len).unwrap_or(usize::MAX))?))
                    });
                return Some(match record {
                    Ok((op, body)) => {
                        self.at += 9 + body.len();
                        Ok((op, body.to_vec()))
                    }
                    Err(e) => {
                        self.at = self.chunk.len();
                        Err(format!("a chunk's record: {e}"))
                    }
                });
            }
            let (opcode, data) = match self.reader.next_event()? {
                Ok(LinearReadEvent::ReadRequest(need)) => {
                    match self.file.read(self.reader.insert(need)) {
                        Ok(read) => self.reader.notify_read(read),
                        Err(e) => return Some(Err(e.to_string())),
                    }
                    continue;
                }
                Ok(LinearReadEvent::Record { opcode, data }) => (opcode, data),
                Err(e) => return Some(Err(e.to_string())),
            };
            if opcode != CHUNK {
                return Some(Ok((opcode, data.to_vec())));
            }
            match chunk_records(data) {
                Ok(records) => (self.chunk, self.at) = (records, 0),
                Err(e) => return Some(Err(e)),
            }
        }
    }

    /// The next message of any topic: (topic index, bytes).
    fn next(&mut self, bag: &mut Messages) -> Option<Result<(usize, Vec<u8>), BagError>> {
        let error = |bag: &Messages, path: &Path, e: String| Some(Err(bag.storage_error(path, e)));
        while let Some(next) = self.next_record() {
            let (opcode, body) = match next {
                Ok(record) => record,
                Err(e) => return error(bag, &self.path, e),
            };
            let record = match McapRecord::parse(opcode, &body) {
                Ok(record) => record,
                Err(e) => return error(bag, &self.path, e),
            };
            match record {
                Some(McapRecord::Schema { id, name }) => {
                    self.schemas.insert(id, name.to_owned());
                }
                Some(McapRecord::Channel {
                    id,
                    schema_id,
                    topic,
                    encoding,
                }) => {
                    let type_name = (self.schemas.get(&schema_id))
                        .map_or("", String::as_str)
                        .to_owned();
                    let topic = bag.topic_index(topic, &type_name, encoding);
                    self.channels.insert(id, topic);
                }
                Some(McapRecord::Message { channel_id, data }) => {
                    let Some(&topic) = self.channels.get(&channel_id) else {
                        let e = format!("a message on channel {channel_id} before it");
                        return error(bag, &self.path, e);
                    };
                    return Some(Ok((topic, data.to_vec())));
                }
                None => {}
            }
        }
        None
    }
}

/// MCAP's Chunk opcode.
const CHUNK: u8 = 0x06;

/// A chunk record's records, decompressed and checked against its size and CRC.
fn chunk_records(body: &[u8]) -> Result<Vec<u8>, String> {
    let mut f = Fields(body);
    f.take(16)?; // message_start_time, message_end_time
    let size = f.u64()?;
    let crc = f.u32()?;
    let compression = f.string()?;
    let records_len = f.u64()?;
    let records = f.take(usize::try_from(records_len).unwrap_or(usize::MAX))?;
    let size = match usize::try_from(size) {
        Ok(size) if size <= RECORD_LIMIT => size,
        _ => {
            return Err(format!(
                "a chunk of {size} bytes uncompressed, over the limit"
            ))
        }
    };
    let records = match compression {
        "" => records.to_vec(),
        "zstd" => zstd::bulk::decompress(records, size).map_err(|e| format!("zstd: {e}"))?,
        "lz4" => {
            let mut out = Vec::new();
            let decoder = lz4::Decoder::new(records).map_err(|e| format!("lz4: {e}"))?;
            decoder
                .take(size as u64 + 1)
                .read_to_end(&mut out)
                .map_err(|e| format!("lz4: {e}"))?;
            out
        }
        other => return Err(format!("Unsupported compression format `{other}`")),
    };
    if records.len() != size {
        return Err(format!(
            "a chunk of {} bytes uncompressed, its header says {size}",
            records.len()
        ));
    }
    // A CRC of 0 means none was written.
    if crc != 0 && crc32fast::hash(&records) != crc {
        return Err("a chunk whose CRC does not match its records".into());
    }
    Ok(records)
}

/// The three MCAP records a replay needs, read by hand from the record's bytes: the `mcap`
/// crate's `parse_record` allocates the length a string claims before checking it against the
/// record (a fuzzed file asked it for 3.5 GB).
enum McapRecord<'a> {
    Schema {
        id: u16,
        name: &'a str,
    },
    Channel {
        id: u16,
        schema_id: u16,
        topic: &'a str,
        encoding: &'a str,
    },
    Message {
        channel_id: u16,
        data: &'a [u8],
    },
}

/// Little-endian fields taken from the front of a record.
struct Fields<'a>(&'a [u8]);

impl<'a> Fields<'a> {
    fn take(&mut self, n: usize) -> Result<&'a [u8], String> {
        if n > self.0.len() {
            return Err(format!(
                "a record field of {n} bytes in {} left",
                self.0.len()
            ));
        }
        let (head, rest) = self.0.split_at(n);
        self.0 = rest;
        Ok(head)
    }

    fn u16(&mut self) -> Result<u16, String> {
        Ok(u16::from_le_bytes(
            self.take(2)?.try_into().unwrap_or_default(),
        ))
    }

    fn u32(&mut self) -> Result<u32, String> {
        Ok(u32::from_le_bytes(
            self.take(4)?.try_into().unwrap_or_default(),
        ))
    }

    fn u64(&mut self) -> Result<u64, String> {
        Ok(u64::from_le_bytes(
            self.take(8)?.try_into().unwrap_or_default(),
        ))
    }

    fn string(&mut self) -> Result<&'a str, String> {
        let len = self.u32()? as usize;
        std::str::from_utf8(self.take(len)?).map_err(|_| "a record string that is not UTF-8".into())
    }
}

impl<'a> McapRecord<'a> {
    /// MCAP's opcodes for Schema, Channel and Message; other records are none of ours.
    fn parse(opcode: u8, body: &'a [u8]) -> Result<Option<Self>, String> {
        let mut f = Fields(body);
        Ok(Some(match opcode {
            0x03 => McapRecord::Schema {
                id: f.u16()?,
                name: f.string()?,
            },
            0x04 => McapRecord::Channel {
                id: f.u16()?,
                schema_id: f.u16()?,
                topic: f.string()?,
                encoding: f.string()?,
            },
            0x05 => {
                let channel_id = f.u16()?;
                // sequence (u32), log_time and publish_time (u64 each), then the data.
                f.take(4 + 8 + 8)?;
                McapRecord::Message {
                    channel_id,
                    data: f.0,
                }
            }
            _ => return Ok(None),
        }))
    }
}

/// One `.db3` file, read in row order a batch at a time.
struct SqliteFile {
    path: PathBuf,
    connection: rusqlite::Connection,
    /// The database's topic id → topic index.
    topics: BTreeMap<i64, usize>,
    /// Rows fetched and not yet returned.
    batch: VecDeque<(usize, Vec<u8>)>,
    last_id: i64,
    done: bool,
}

impl SqliteFile {
    /// The file the bag names `path`, read from `read_from` (itself, or its unpacked copy).
    fn open(path: &Path, read_from: &Path, bag: &mut Messages) -> Result<SqliteFile, BagError> {
        let error = |e: rusqlite::Error| bag_error(path, e);
        // A missing file would otherwise be created, empty, by sqlite.
        if !read_from.is_file() {
            return Err(BagError::Io {
                path: path.to_owned(),
                source: std::io::Error::new(std::io::ErrorKind::NotFound, "no such file"),
            });
        }
        let flags = rusqlite::OpenFlags::SQLITE_OPEN_READ_ONLY;
        let connection = rusqlite::Connection::open_with_flags(read_from, flags).map_err(error)?;
        let mut topics = BTreeMap::new();
        {
            let mut statement = (connection)
                .prepare("SELECT id, name, type, serialization_format FROM topics ORDER BY id")
                .map_err(error)?;
            let rows = statement
                .query_map([], |row| {
                    Ok((row.get::<_, i64>(0)?, row.get(1)?, row.get(2)?, row.get(3)?))
                })
                .map_err(error)?;
            for row in rows {
                let (id, name, type_name, encoding): (i64, String, String, String) =
                    row.map_err(error)?;
                topics.insert(id, bag.topic_index(&name, &type_name, &encoding));
            }
        }
        Ok(SqliteFile {
            path: path.to_owned(),
            connection,
            topics,
            batch: VecDeque::new(),
            last_id: i64::MIN,
            done: false,
        })
    }

    fn next(&mut self, bag: &mut Messages) -> Option<Result<(usize, Vec<u8>), BagError>> {
        if self.batch.is_empty() && !self.done {
            if let Err(e) = self.fetch(bag) {
                self.done = true;
                return Some(Err(bag.storage_error(&self.path, e.to_string())));
            }
        }
        self.batch.pop_front().map(Ok)
    }

    /// The next rows after the last id, of the wanted topic only (all topics without one).
    fn fetch(&mut self, bag: &Messages) -> Result<(), rusqlite::Error> {
        let wanted: Vec<i64> = (self.topics.iter())
            .filter(|(_, &topic)| bag.is_wanted(topic))
            .map(|(&id, _)| id)
            .collect();
        if wanted.is_empty() {
            self.done = true;
            return Ok(());
        }
        // The ids are integers read from the file itself, so listing them is no injection.
        let list = (wanted.iter().map(i64::to_string))
            .collect::<Vec<_>>()
            .join(",");
        let sql = format!(
            "SELECT id, topic_id, data FROM messages \
             WHERE id > ?1 AND topic_id IN ({list}) ORDER BY id LIMIT {SQLITE_BATCH}"
        );
        let mut statement = self.connection.prepare_cached(&sql)?;
        let rows = statement.query_map([self.last_id], |row| {
            Ok((
                row.get::<_, i64>(0)?,
                row.get::<_, i64>(1)?,
                row.get::<_, Vec<u8>>(2)?,
            ))
        })?;
        for row in rows {
            let (id, topic_id, data) = row?;
            self.last_id = id;
            let topic = self.topics[&topic_id];
            self.batch.push_back((topic, data));
        }
        self.done = self.batch.len() < SQLITE_BATCH;
        Ok(())
    }
}

fn bag_error(path: &Path, e: rusqlite::Error) -> BagError {
    BagError::Storage {
        path: path.to_owned(),
        after: None,
        message: e.to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_record_string_longer_than_its_record_is_refused_unallocated() {
        // A Channel record whose topic claims 3.5 GB in a 12-byte body.
        let mut body = vec![1, 0, 2, 0];
        body.extend_from_slice(&3_503_345_872u32.to_le_bytes());
        body.extend_from_slice(b"/sca");
        let error = McapRecord::parse(0x04, &body).err().unwrap();
        assert!(error.contains("3503345872 bytes in 4 left"), "{error}");
        // A message's data is the rest of its record.
        let mut message = vec![7, 0];
        message.extend_from_slice(&[0; 20]);
        message.extend_from_slice(b"cdr");
        match McapRecord::parse(0x05, &message) {
            Ok(Some(McapRecord::Message { channel_id, data })) => {
                assert_eq!((channel_id, data), (7, &b"cdr"[..]));
            }
            _ => panic!("not a message"),
        }
        assert!(McapRecord::parse(0x0C, &body).unwrap().is_none());
    }

    #[test]
    fn a_record_longer_than_its_file_is_refused_before_it_is_buffered() {
        // The magic, then a Header record claiming 100 MB in a 40-byte file: the reader would
        // otherwise grow its buffer to the claim before finding the file short.
        let mut bytes = b"\x89MCAP0\r\n".to_vec();
        bytes.push(0x01);
        bytes.extend_from_slice(&100_000_000u64.to_le_bytes());
        bytes.extend_from_slice(&[0; 23]);
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("x.mcap");
        std::fs::write(&path, &bytes).unwrap();
        let mut file = McapFile::open(&path, &path).unwrap();
        let error = file.next_record().unwrap().unwrap_err();
        assert!(
            error.contains("length exceeds limit: `100000000`"),
            "{error}"
        );
    }
}

// Snapshot and tracks CSV: the contract's dialect, and a table of malformed inputs that
// must each give a message naming the line (and column) and what was wrong.
#include <gtest/gtest.h>

#include "fieldcal/base/errors.h"
#include "fieldcal/io/csv_reader.h"
#include "fieldcal/io/snapshot.h"
#include "fieldcal/io/tracks.h"
#include "io/csv_table.h"
#include "synthetic.h"

using namespace fieldcal;

namespace {
const char* kHeader = "true_x,true_y,true_z,meas_x,meas_y,meas_z\n";

std::string rows(int n) {
  std::string s;
  for (int i = 0; i < n; ++i)
    s += std::to_string(i * 10) + "," + std::to_string(i % 3) + ",5," + std::to_string(i * 10 + 1 + (i * i) % 7) + ",1,6\n";
  return s;
}

struct BadCase {
  const char* name;
  std::string text;
  long line;
  long column;  // 0: not checked
  const char* fragment;
};
}  // namespace

TEST(SnapshotCsv, ReadsTheContractDialect) {
  std::string text =
      "\xEF\xBB\xBF# a comment\r\n# units: in\r\n# transmitter: 90, 90, 0\r\n# site: lab 3\r\n"
      "I,J,K,meas_x,meas_y,meas_z,true_x,true_y,true_z,meas_qw,meas_qx,meas_qy,meas_qz,sd_x,sd_y,sd_z,samples,sensor,extra\r\n"
      "0,0,0,1.5,2,3,1,2,3,1,0,0,0,0.1,0.1,0.2,50,\"s, 1\",ignored\r\n"
      "1,0,0,11.5,2,3,10,2,3,0.70710678,0.70710678,0,0,0.1,0.1,0.2,50,s2,x\r\n";
  Snapshot s = parseSnapshot(text, "snap.csv");
  EXPECT_EQ(s.unit, Unit::Inch);
  ASSERT_TRUE(s.transmitter);
  EXPECT_EQ(*s.transmitter, Eigen::Vector3d(90, 90, 0));
  ASSERT_EQ(s.nodes.size(), 2u);
  EXPECT_TRUE(s.hasLattice());
  EXPECT_FALSE(s.hasOrientation());  // no true_q columns
  EXPECT_EQ(s.nodes[1].measPos, Eigen::Vector3d(11.5, 2, 3));
  EXPECT_EQ(s.nodes[1].truePos, Eigen::Vector3d(10, 2, 3));
  EXPECT_EQ(s.nodes[0].sensor, "s, 1");
  EXPECT_EQ(*s.nodes[0].samples, 50);
  EXPECT_EQ(s.nodes[1].line, 7);
  EXPECT_NEAR(s.nodes[1].measQuat->norm(), 1.0, 1e-15);
  ASSERT_EQ(s.metadata.size(), 1u);
  EXPECT_EQ(s.metadata[0].second, "lab 3");
}

TEST(SnapshotCsv, WriteReadRoundTripIsExact) {
  Snapshot s = fieldcal::testing::latticeSnapshot(3, 3, 2, 0.37, 4);
  s.transmitter = Eigen::Vector3d(0.1, 1.0 / 3.0, 2e-17);
  s.nodes[0].measQuat = s.nodes[0].trueQuat = Eigen::Quaterniond::Identity();
  Snapshot back = parseSnapshot(formatSnapshot(s), "x.csv");
  ASSERT_EQ(back.nodes.size(), s.nodes.size());
  for (std::size_t i = 0; i < s.nodes.size(); ++i) {
    EXPECT_EQ(back.nodes[i].measPos, s.nodes[i].measPos);
    EXPECT_EQ(back.nodes[i].truePos, s.nodes[i].truePos);
    EXPECT_EQ(back.nodes[i].ijk, s.nodes[i].ijk);
  }
  EXPECT_EQ(*back.transmitter, *s.transmitter);
}

TEST(SnapshotCsv, MalformedInputsNameLineColumnAndReason) {
  const std::vector<BadCase> cases = {
      {"empty file", "", 0, 0, "file is empty"},
      {"only comments", "# units: cm\n", 1, 0, "no header row"},
      {"header only", kHeader, 1, 0, "header but no data rows"},
      {"missing column", "true_x,true_y,meas_x,meas_y,meas_z\n1,2,3,4,5\n", 1, 0, "missing required column 'true_z'"},
      {"word", std::string(kHeader) + rows(2) + "1,2,3,four,5,6\n", 4, 7, "expected a number in column 'meas_x', got 'four'"},
      {"nan", std::string(kHeader) + "1,2,nan,4,5,6\n", 2, 5, "non-finite value in column 'true_z'"},
      {"inf", std::string(kHeader) + rows(1) + "1,2,3,4,-inf,6\n", 3, 9, "non-finite value in column 'meas_y'"},
      {"overflow", std::string(kHeader) + "1e999,2,3,4,5,6\n", 2, 1, "number out of range in column 'true_x'"},
      {"short row", std::string(kHeader) + "1,2,3,4,5\n", 2, 10, "expected 6 fields, got 5"},
      {"long row", std::string(kHeader) + "1,2,3,4,5,6,7\n", 2, 13, "expected 6 fields, got 7"},
      {"empty value", std::string(kHeader) + "1,,3,4,5,6\n", 2, 3, "empty value in column 'true_y'"},
      {"duplicate nodes", std::string(kHeader) + "1,2,3,4,5,6\n7,8,9,4,5,6\n", 3, 0, "duplicate node"},
      {"unknown units", std::string("# units: furlongs\n") + kHeader + rows(2), 1, 10, "unknown units 'furlongs'"},
      {"binary garbage", std::string(kHeader) + std::string("1,2,\0\x01\x02", 7), 2, 0, "binary data"},
      {"unterminated quote", std::string("true_x,true_y,true_z,meas_x,meas_y,meas_z,sensor\n1,2,3,4,5,6,\"abc\n"), 2, 13, "unterminated"},
      {"partial ijk", std::string("i,j,true_x,true_y,true_z,meas_x,meas_y,meas_z\n0,0,1,2,3,4,5,6\n"), 1, 0, "i,j,k"},
      {"bad index", std::string("i,j,k,true_x,true_y,true_z,meas_x,meas_y,meas_z\n0,0.5,0,1,2,3,4,5,6\n"), 2, 3, "integer lattice index"},
      {"duplicate ijk", std::string("i,j,k,true_x,true_y,true_z,meas_x,meas_y,meas_z\n0,0,0,1,2,3,4,5,6\n0,0,0,7,8,9,10,11,12\n"), 3, 0, "duplicate lattice index"},
      {"bad quaternion", std::string("true_x,true_y,true_z,meas_x,meas_y,meas_z,meas_qw,meas_qx,meas_qy,meas_qz\n1,2,3,4,5,6,2,0,0,0\n"), 2, 13, "not a unit quaternion"},
      {"duplicate column", std::string("true_x,true_x,true_y,true_z,meas_x,meas_y,meas_z\n1,1,2,3,4,5,6\n"), 1, 8, "duplicate column"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.name);
    try {
      parseSnapshot(c.text, "bad.csv");
      ADD_FAILURE() << "accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), "bad.csv");
      EXPECT_EQ(e.line(), c.line) << e.what();
      if (c.column) {
        EXPECT_EQ(e.column(), c.column) << e.what();
      }
      EXPECT_NE(std::string(e.what()).find(c.fragment), std::string::npos) << e.what();
    }
  }
}

TEST(SnapshotCsv, FileLevelErrors) {
  EXPECT_THROW(readSnapshotFile("/nonexistent/snap.csv"), InputError);
  try {
    readSnapshotFile("/tmp");
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("is a directory"), std::string::npos);
  }
}

TEST(TracksCsv, ReadsGroupsAndOptionalAxisValue) {
  std::string text =
      "# units: mm\ntrack,axis,meas_x,meas_y,meas_z,true_x,true_y,true_z\n"
      "a,x,1,2,3,,20,30\nb,Y,4,5,6,40,,60\na,x,7,8,9,5,20,30\n";
  TrackSet t = parseTracks(text, "t.csv");
  EXPECT_EQ(t.unit, Unit::Millimetre);
  ASSERT_EQ(t.tracks.size(), 2u);
  EXPECT_EQ(t.tracks[0].name, "a");
  EXPECT_EQ(t.tracks[0].samples.size(), 2u);
  EXPECT_TRUE(std::isnan(t.tracks[0].samples[0].truth.x()));
  EXPECT_EQ(t.tracks[1].axis, 1);
  EXPECT_EQ(t.sampleCount(), 3u);
  TrackSet back = parseTracks(formatTracks(t), "t2.csv");
  EXPECT_EQ(back.tracks[0].samples[1].meas, t.tracks[0].samples[1].meas);
  convertUnits(t, Unit::Centimetre);
  EXPECT_DOUBLE_EQ(t.tracks[1].samples[0].meas.x(), 0.4);
}

TEST(TracksCsv, MalformedInputs) {
  const std::string h = "track,axis,meas_x,meas_y,meas_z,true_x,true_y,true_z\n";
  const std::vector<BadCase> cases = {
      {"bad axis", h + "a,w,1,2,3,4,5,6\n", 2, 3, "axis must be x, y or z"},
      {"axis change", h + "a,x,1,2,3,4,5,6\na,y,1,2,3,4,5,6\n", 3, 3, "changes axis"},
      {"missing fixed coord", h + "a,x,1,2,3,4,,6\n", 2, 13, "empty value in column 'true_y'"},
      {"no track column", "axis,meas_x,meas_y,meas_z,true_x,true_y,true_z\nx,1,2,3,4,5,6\n", 1, 0, "'track'"},
      {"empty name", h + ",x,1,2,3,4,5,6\n", 2, 1, "empty track name"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.name);
    try {
      parseTracks(c.text, "t.csv");
      ADD_FAILURE() << "accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(e.line(), c.line) << e.what();
      if (c.column) {
        EXPECT_EQ(e.column(), c.column) << e.what();
      }
      EXPECT_NE(std::string(e.what()).find(c.fragment), std::string::npos) << e.what();
    }
  }
}

// The streaming reader behind parseCsvTable and `fieldcal-cli correct`: one line at a
// time, the header and the current line only, the same checks and messages.
TEST(CsvReader, StreamsLineByLine) {
  CsvReader r("in.csv");
  EXPECT_EQ(r.next("\xEF\xBB\xBF# units: mm\r"), CsvReader::Kind::Comment);
  EXPECT_EQ(r.comment().key, "units");
  EXPECT_EQ(r.comment().value, "mm");
  EXPECT_TRUE(r.hadCarriageReturn());
  EXPECT_EQ(r.text(), "# units: mm");  // no BOM, no '\r'
  EXPECT_EQ(csvUnitsComment(r.comment(), "in.csv"), Unit::Millimetre);
  EXPECT_EQ(r.next("   "), CsvReader::Kind::Blank);
  EXPECT_EQ(r.next(" T , X,\"y\",z,note"), CsvReader::Kind::Header);
  EXPECT_EQ(r.headerLine(), 3);
  EXPECT_EQ(r.header(), (std::vector<std::string>{"t", "x", "y", "z", "note"}));
  EXPECT_EQ(r.requireColumn("z"), 3);
  EXPECT_FALSE(r.quaternionColumns("q"));
  // A quote inside an unquoted field is an ordinary character; a quoted field keeps its
  // commas, with "" for a quote.
  const std::string row = "7, 1.5 ,\"2\",3,12\" ruler";
  EXPECT_EQ(r.next(row), CsvReader::Kind::Row);
  EXPECT_EQ(r.lineNumber(), 4);
  std::vector<CsvSpan> spans;
  r.readRow(r.text(), r.lineNumber(), spans);
  ASSERT_EQ(spans.size(), 5u);
  std::string scratch;
  EXPECT_EQ(csvFieldValue(row, spans[1], scratch), "1.5");
  EXPECT_EQ(spans[1].column, 4);
  EXPECT_EQ(row.substr(spans[1].begin, spans[1].end - spans[1].begin), " 1.5 ");  // raw bytes
  EXPECT_EQ(csvFieldValue(row, spans[2], scratch), "2");
  EXPECT_EQ(spans[2].column, 9);
  EXPECT_EQ(csvFieldValue(row, spans[4], scratch), "12\" ruler");
  const std::string quoted = "1,2,3,4,\"a \"\"b\"\", c\"";
  EXPECT_EQ(r.next(quoted), CsvReader::Kind::Row);
  r.readRow(r.text(), r.lineNumber(), spans);
  ASSERT_EQ(spans.size(), 5u);
  EXPECT_EQ(csvFieldValue(quoted, spans[4], scratch), "a \"b\", c");
  EXPECT_EQ(r.next("# a comment between rows"), CsvReader::Kind::Comment);
  EXPECT_TRUE(r.comment().key.empty());
  r.finish();
  // Memory does not grow with the input: a million rows leave nothing behind.
  for (int i = 0; i < 1000000; ++i) ASSERT_EQ(r.next("1,2,3,4,5"), CsvReader::Kind::Row);
  EXPECT_EQ(r.lineNumber(), 1000006);
  EXPECT_EQ(r.header().size(), 5u);
}

TEST(CsvReader, RefusesWhatTheTableReaderRefusesInTheSameWords) {
  struct Case {
    const char* name;
    std::vector<std::string> lines;
    long line, column;
    const char* what;
  };
  const std::vector<Case> cases = {
      {"short row", {"x,y,z", "1,2"}, 2, 4, "expected 3 fields, got 2"},
      {"long row", {"x,y,z", "1,2,3,4"}, 2, 7, "expected 3 fields, got 4"},
      {"open quote", {"x,y,z", "1,\"2,3"}, 2, 3, "unterminated quoted field"},
      {"open quote in header", {"x,\"y,z"}, 1, 3, "unterminated quoted field"},
      {"empty name", {"x,,z"}, 1, 3, "empty column name in header"},
      {"duplicate name", {"x,y,X"}, 1, 5,
       "duplicate column 'x' in header: column 3 'X' (at byte 5) repeats column 1 'x' (at byte 1); names are "
       "case-insensitive"},
      {"unknown units", {"# units: parsecs"}, 1, 10, "unknown units 'parsecs' (expected mm, cm, m, in or ft)"},
      {"partial quaternion", {"x,y,z,qw,qx"}, 1, 0, "missing column 'qy' (orientation needs qw,qx,qy,qz)"},
      {"missing column", {"a,b,c"}, 1, 0, "missing required column 'x'"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.name);
    CsvReader r("in.csv");
    std::vector<CsvSpan> spans;
    try {
      for (const auto& l : c.lines) {
        CsvReader::Kind k = r.next(l);
        if (k == CsvReader::Kind::Row) r.readRow(r.text(), r.lineNumber(), spans);
        if (k == CsvReader::Kind::Comment) csvUnitsComment(r.comment(), r.source());
        if (k == CsvReader::Kind::Header) {
          r.quaternionColumns("q");
          r.requireColumn("x");
        }
      }
      ADD_FAILURE() << "accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), "in.csv");
      EXPECT_EQ(e.line(), c.line) << e.what();
      EXPECT_EQ(e.column(), c.column) << e.what();
      EXPECT_EQ(e.reason(), c.what);
    }
    // The table reader says the same of the same text (when it is a table at all).
    std::string text;
    for (const auto& l : c.lines) text += l + "\n";
    if (std::string(c.name) != "unknown units" && std::string(c.name) != "partial quaternion" &&
        std::string(c.name) != "missing column") {
      try {
        parseSnapshot(text, "in.csv");
        ADD_FAILURE() << "the table reader accepted it";
      } catch (const InputError& e) {
        EXPECT_EQ(e.line(), c.line) << e.what();
        EXPECT_EQ(e.column(), c.column) << e.what();
        EXPECT_EQ(e.reason(), c.what);
      }
    }
  }
  // Numbers, the rows a worker thread checks without throwing, the end of the input.
  EXPECT_EQ(csvNumberProblem("1e-3", "x"), "");
  EXPECT_EQ(csvNumberProblem("", "x"), "empty value in column 'x'");
  EXPECT_EQ(csvNumberProblem("five", "y"), "expected a number in column 'y', got 'five'");
  EXPECT_EQ(csvNumberProblem("-inf", "z"), "non-finite value in column 'z': '-inf'");
  EXPECT_EQ(csvNumberProblem("1e999", "z"), "number out of range in column 'z': '1e999'");
  CsvReader r("in.csv");
  r.next("x,y,z");
  std::vector<CsvSpan> spans;
  CsvProblem p;
  EXPECT_FALSE(r.splitRow("1,2", 9, spans, p));
  EXPECT_EQ(p.line, 9);
  EXPECT_EQ(p.column, 4);
  EXPECT_EQ(p.what, "expected 3 fields, got 2");
  EXPECT_TRUE(r.splitRow("1,2,3", 10, spans, p));
  try {
    r.checkText(std::string("1,2,3\n4,\0", 9), 12);
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 13);
    EXPECT_EQ(e.column(), 3);
    EXPECT_EQ(e.reason(), "binary data (NUL byte): not a CSV text file");
  }
  CsvReader empty("e.csv");
  empty.next("");
  EXPECT_THROW(empty.finish(), InputError);
  CsvReader comments("c.csv");
  comments.next("# only a comment");
  try {
    comments.finish();
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 1);
    EXPECT_EQ(e.reason(), "no header row (only comments)");
  }
}

// Issue 16, item 7: the header was read in time quadratic in the number of columns (a
// duplicate search per name). 300 000 distinct names, and a duplicate at the very end still
// found naming both columns. (No timing threshold: the quadratic search compared 4.5e10
// pairs of names here.)
TEST(CsvReader, WideHeaderIsLinearAndDuplicatesNameBothColumns) {
  std::string header;
  const int n = 300000;
  for (int i = 0; i < n; ++i) header += "c" + std::to_string(i) + ",";
  header += "x,y,z";
  CsvReader r("wide.csv");
  ASSERT_EQ(r.next(header), CsvReader::Kind::Header);
  EXPECT_EQ(r.header().size(), std::size_t(n) + 3);
  EXPECT_EQ(r.requireColumn("z"), n + 2);
  CsvReader d("wide.csv");
  const std::string dup = header + ",C17";
  try {
    d.next(dup);
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 1);
    EXPECT_EQ(e.column(), long(dup.size()) - 2);
    EXPECT_NE(e.reason().find("duplicate column 'c17' in header: column 300004 'C17'"), std::string::npos)
        << e.reason();
    EXPECT_NE(e.reason().find("repeats column 18 'c17' (at byte"), std::string::npos) << e.reason();
  }
}

// Issue 16, item 12b: a line over 1 MiB was accepted from a file (the stream refused it).
TEST(CsvTable, LinesOverOneMiBAreRefusedWithTheirLine) {
  const std::string head = "true_x,true_y,true_z,meas_x,meas_y,meas_z,note\n0,0,0,0,0,0,a\n";
  std::string ok = "1,2,3,4,5,6,";
  ok += std::string(kCsvMaxLineBytes - ok.size(), 'a');
  EXPECT_EQ(ok.size(), kCsvMaxLineBytes);
  EXPECT_NO_THROW(detail::parseCsvTable(head + ok + "\n", "s.csv"));
  try {
    detail::parseCsvTable(head + ok + "a\n", "s.csv");
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 3);
    EXPECT_EQ(e.reason(), "line of 1048577 bytes is longer than the limit of 1048576 bytes");
  }
}

// Issue 16, item 9: a NUL byte is reported at its own line and column.
TEST(CsvTable, NulByteIsReportedAtItsLineAndColumn) {
  std::string text = "true_x,true_y,true_z,meas_x,meas_y,meas_z\n";
  for (int i = 0; i < 1498; ++i) text += std::to_string(i) + ",0,0,0,0,0\n";
  text += std::string("1,2,") + '\0' + "3,4,5,6\n";
  try {
    detail::parseCsvTable(text, "n.csv");
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 1500);
    EXPECT_EQ(e.column(), 5);
  }
}

TEST(CsvReader, HeaderNamesAreReadInTheReadersDialectAndTellATracksFile) {
  // What the app peeks at (ui/file_peek): the names as the reader takes them.
  using V = std::vector<std::string>;
  EXPECT_EQ(csvHeaderNames("\xEF\xBB\xBF Track , \"AXIS\",meas_x"), (V{"track", "axis", "meas_x"}));
  EXPECT_EQ(csvHeaderNames("\"a,b\",c"), (V{"a,b", "c"}));
  EXPECT_TRUE(csvHeaderNames("\"open,x").empty());  // an unterminated quote names nothing
  EXPECT_TRUE(isTracksHeader(csvHeaderNames("track,axis,meas_x,meas_y,meas_z")));
  EXPECT_FALSE(isTracksHeader(csvHeaderNames("i,j,k,meas_x,meas_y,meas_z,true_x,true_y,true_z")));
  EXPECT_FALSE(isTracksHeader(csvHeaderNames("track,meas_x")));  // a tracks file needs its axis
}

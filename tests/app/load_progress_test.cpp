// Tests of the progress bar's line (src/app/load_progress.cpp): the bar, the percentage and
// the sizes, a file that grew past its size, an unknown size, the parse after the read, and
// the width cut.
#include "app/load_progress.h"

#include <unistd.h>

#include <string>

#include "harness/test.h"

TEST(LoadProgress, LineShowsBarPercentAndSizes) {
  // 12.3 of 24.6 MB is 50%: 10 of the 20 marks.
  CHECK_EQ(rt::progress_line("bunny.obj", 12'300'000, 24'600'000, false, 0),
           "reading bunny.obj [##########..........]  50%  12.3 of 24.6 MB");
  CHECK_EQ(rt::progress_line("a.ply", 0, 3'000'000, false, 0),
           "reading a.ply [....................]   0%  0.0 of 3.0 MB");
  // A file that grew while read: the bar stops full.
  CHECK_EQ(rt::progress_line("a.ply", 4'000'000, 3'000'000, false, 0),
           "reading a.ply [####################] 100%  4.0 of 3.0 MB");
}

TEST(LoadProgress, UnknownSizeAndParsing) {
  CHECK_EQ(rt::progress_line("pipe", 5'000'000, 0, false, 0), "reading pipe (5.0 MB read)");
  CHECK_EQ(rt::progress_line("bunny.obj", 24'600'000, 24'600'000, true, 0),
           "parsing bunny.obj (24.6 MB read)");
}

// A pipe's size is not known: its end is the report that adds no byte, and the bar then
// says the parse, as for a file read whole.
TEST(LoadProgress, ReadToTheEnd) {
  CHECK(!rt::read_to_end(0, 4'194'304, 0));          // a pipe's first chunk
  CHECK(!rt::read_to_end(4'194'304, 5'000'000, 0));  // its last, shorter one
  CHECK(rt::read_to_end(5'000'000, 5'000'000, 0));   // the report at its end
  CHECK(rt::read_to_end(0, 0, 0));                   // an empty pipe
  CHECK(!rt::read_to_end(0, 1, 2));
  CHECK(rt::read_to_end(1, 2, 2));
  CHECK(rt::read_to_end(0, 3, 2));  // a file that grew while read
}

TEST(LoadProgress, LineIsCutToTheWidth) {
  CHECK_EQ(rt::progress_line("bunny.obj", 1, 2, false, 12), "reading bunn");
}

TEST(LoadProgress, DisabledBarDrawsNothingAndStopsAtOnce) {
  // Not a terminal: no thread, and the reporter only stores the figures.
  rt::LoadProgress progress("x", -1, false);
  progress.reporter()(1, 2);
}

// A scene's next chunk read while its mesh is parsed (the peek after a first mesh past the
// store budget) shows under the scene's name, and the mesh, reported again, takes the bar back
// with its own figures: never the mesh's name with the scene's "parsing". The bar draws once
// its delay is over; the test reads what it drew.
TEST(LoadProgress, EachFileShownWithItsOwnFigures) {
  int fds[2];
  REQUIRE(::pipe(fds) == 0);
  std::string drawn;
  {
    rt::LoadProgress progress("s.scene", fds[1], true);
    const rt::ProgressFor files = progress.files();
    const rt::ReadProgress scene = files("dir/s.scene");
    scene(4'000'000, 5'000'000);
    const rt::ReadProgress mesh = files("dir/big.obj");
    mesh(10'000'000, 50'000'000);
    scene(5'000'000, 5'000'000);  // the scene's last chunk: read to its end
    mesh(20'000'000, 50'000'000);
    char buf[512];
    const ssize_t n = ::read(fds[0], buf, sizeof buf);  // the first drawing, once it comes
    REQUIRE(n > 0);
    drawn.assign(buf, static_cast<std::size_t>(n));
  }
  ::close(fds[1]);
  ::close(fds[0]);
  CHECK(drawn.find(rt::progress_line("big.obj", 20'000'000, 50'000'000, false, 79)) !=
        std::string::npos);
  CHECK(drawn.find("parsing") == std::string::npos);
}

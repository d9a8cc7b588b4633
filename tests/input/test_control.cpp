// label/jump/next loops, if-elif-else, include, print file|append|screen|universe, log, echo,
// clear and quit. Each expected string is what `lmp -log none -in deck` (Debian LAMMPS 29Sep2021
// - Update 2) printed for the same deck (with the same files beside it).
#include "input/DeckRunner.h"

#include <gtest/gtest.h>

namespace granula::test {
namespace {

TEST(Control, LoopWithNextAndJumpSelf) {
    DeckRunner r;
    EXPECT_EQ(r.run("variable i loop 3\nlabel top\nprint \"i=$i\"\nnext i\njump SELF top\n"
                    "print \"after loop\"\n"),
              "i=1\ni=2\ni=3\nafter loop\n");
    // next with two variables stops when the first runs out (lmp 2021: "1x 2y end")
    EXPECT_EQ(r.run("variable a index 1 2 3\nvariable b index x y\nlabel l\nprint \"$a$b\"\n"
                    "next a b\njump SELF l\nprint end\n"),
              "1x\n2y\nend\n");
    // jump SELF without a label reads the deck again from the top
    EXPECT_EQ(r.run("variable a index 1 2\nprint \"$a\"\nnext a\njump SELF\n"), "1\n2\n");
    // nested loops
    EXPECT_EQ(r.run("variable i loop 2\nlabel a\nvariable j loop 2\nlabel b\nprint \"$i $j\"\n"
                    "next j\njump SELF b\nnext i\njump SELF a\n"),
              "1 1\n1 2\n2 1\n2 2\n");
}

TEST(Control, JumpToAnotherFile) {
    DeckRunner r;
    r.write("jf.in", "print \"in jumped file\"\nlabel here\nprint \"at here\"\n");
    EXPECT_EQ(r.run("jump ${dir}/jf.in here\nprint never\n"), "at here\n");
    EXPECT_EQ(r.run("jump ${dir}/jf.in\n"), "in jumped file\nat here\n");
    // a loop over a file's own name, as LAMMPS decks write "jump in.deck label"
    const std::string self =
        r.write("self.in", "variable j index a b\nlabel again\nprint \"$j\"\nnext j\njump " +
                               (r.dir / "self.in").string() + " again\nprint done\n");
    EXPECT_EQ(r.run("include " + self + "\n"), "a\nb\ndone\n");
}

TEST(Control, JumpErrors) {
    DeckRunner r;
    // lmp 2021: "ERROR: Label wasn't found in input script", "Cannot open input script"
    EXPECT_NE(r.error("jump SELF nowhere\nprint x\n").find("Label wasn't found"),
              std::string::npos);
    EXPECT_NE(r.error("jump ${dir}/nofile.in\n").find("Cannot open input script"),
              std::string::npos);
    EXPECT_NE(r.error("next nosuch\n").find("'nosuch'"), std::string::npos);
    EXPECT_NE(r.error("variable s string x\nnext s\n").find("Invalid variable style with next"),
              std::string::npos);
    EXPECT_NE(r.error("label\n").find("Illegal label command"), std::string::npos);
}

TEST(Control, IfElifElse) {
    DeckRunner r;
    EXPECT_EQ(r.run("variable j index a b c\nlabel again\n"
                    "if \"$j == a\" then \"print first\" elif \"$j == b\" \"print second\" else "
                    "\"print other\"\nnext j\njump SELF again\n"),
              "first\nsecond\nother\n");
    EXPECT_EQ(r.run("if \"1 > 2\" then \"print no\" else \"print yes1\" \"print yes2\"\n"),
              "yes1\nyes2\n");
    EXPECT_EQ(r.run("if \"0\" then \"print a\" elif \"1\" \"print b\" \"print c\" else "
                    "\"print d\"\n"),
              "b\nc\n");
    EXPECT_EQ(r.run("if \"(1 < 2) && !(3 < 2)\" then \"print both\"\n"
                    "if \"abc == abc\" then \"print strings-equal\"\n"
                    "if \"a == b\" then \"print never\"\n"
                    "if \"1.0 == 1\" then \"print num-equal\"\n"
                    "if \"1 |^ 1\" then \"print a\" else \"print xor-false\"\n"
                    "if \"2 >= 2 && (1 || 0) && !0\" then \"print logic\"\n"
                    "if \"1e3 > 999\" then \"print exp\"\n"),
              "both\nstrings-equal\nnum-equal\nxor-false\nlogic\nexp\n");
    // the commands of a branch are substituted when they run; print's own quotes protect
    EXPECT_EQ(r.run("variable x index 5\nvariable k equal 5\n"
                    "if \"${k} >= 5 || 0\" then \"print 'val $x'\"\n"),
              "val 5\n");
}

TEST(Control, IfErrors) {
    DeckRunner r;
    // lmp 2021: "ERROR: Illegal if command" / "Invalid Boolean syntax in if command"
    for (const char* deck : {"if 1 print x\n", "if \"1 > 0\" then\n", "if \"1 > 0\"\n",
                             "if \"0\" then \"print a\" else\n"})
        EXPECT_NE(r.error(deck).find("Illegal if command"), std::string::npos) << deck;
    for (const char* deck : {"if \"1 + 1\" then \"print a\"\n", "if \"1 < x\" then \"print a\"\n",
                             "if \"b > a\" then \"print a\"\n", "if \"!x\" then \"print a\"\n",
                             "if \"1 == x\" then \"print a\"\n"})
        EXPECT_NE(r.error(deck).find("Invalid Boolean syntax in if command"), std::string::npos)
            << deck;
    // lmp 2021 silently decides these with an uninitialised value ("x < 1" true, "false" true,
    // "on" false); Granula refuses a word outside == and != instead.
    for (const char* deck : {"if \"x < 1\" then \"print a\"\n", "if \"false\" then \"print a\"\n"})
        EXPECT_NE(r.error(deck).find("Invalid Boolean syntax in if command"), std::string::npos)
            << deck;
}

TEST(Control, IncludeAndVariablesAcrossFiles) {
    DeckRunner r;
    r.write("inc.in", "variable m string from-include\nprint \"inside include\"\n");
    EXPECT_EQ(r.run("variable k equal 5\ninclude ${dir}/inc.in\n"
                    "print \"after include k=$k m=$m\"\n"),
              "inside include\nafter include k=5 m=from-include\n");
    // an error inside an included file names that file and its line
    const std::string bad = r.write("bad.in", "print ok\n\nbogus_command 1\n");
    EXPECT_NE(r.error("include " + bad + "\n").find(bad + ":3: Unknown command 'bogus_command'"),
              std::string::npos);
    // an include loop is an error, not a stack overflow
    const std::string loop = r.write("loop.in", "include " + (r.dir / "loop.in").string() + "\n");
    EXPECT_NE(r.error("include " + loop + "\n").find("nested more than 64 deep"),
              std::string::npos);
    EXPECT_NE(r.error("include ${dir}/nofile.in\n").find("Cannot open input script"),
              std::string::npos);
}

TEST(Control, PrintKeywords) {
    DeckRunner r;
    // lmp 2021: screen shows "to file" and "universe line" twice (screen + universe screen);
    // out1.txt holds "to file\nappend\n"
    EXPECT_EQ(r.run("print \"to file\" file ${dir}/out1.txt\n"
                    "print \"append\" append ${dir}/out1.txt screen no\n"
                    "print \"universe line\" universe yes\n"),
              "to file\nuniverse line\nuniverse line\n");
    EXPECT_EQ(r.read("out1.txt"), "to file\nappend\n");
    EXPECT_EQ(r.run("print \"fresh\" file ${dir}/out1.txt screen no\n"), "");
    EXPECT_EQ(r.read("out1.txt"), "fresh\n");
    // lmp 2021: "ERROR: Illegal print command" for each
    for (const char* deck : {"print a b\n", "print \"x\" file\n", "print \"x\" bogus 1\n",
                             "print \"x\" screen maybe\n", "print\n"})
        EXPECT_NE(r.error(deck).find("print"), std::string::npos) << deck;
}

TEST(Control, LogAndEcho) {
    DeckRunner r;
    // lmp 2021: log2.txt holds the echoed commands (echo log is the default) and the print
    EXPECT_EQ(r.run("log ${dir}/log2.txt\nprint \"in log2\"\nlog none\nprint \"after log none\"\n"),
              "in log2\nafter log none\n");
    EXPECT_EQ(r.read("log2.txt"), "print \"in log2\"\nin log2\nlog none\n");
    r.run("log ${dir}/log2.txt append\nprint more\n");
    EXPECT_EQ(r.read("log2.txt"), "print \"in log2\"\nin log2\nlog none\nprint more\nmore\n");
    EXPECT_EQ(r.run("echo screen\nprint a\necho none\nprint b\n", "none"),
              "print a\na\necho none\nb\n");
    EXPECT_NE(r.error("echo loud\n").find("'loud'"), std::string::npos);
    EXPECT_NE(r.error("log a b\n").find("'b'"), std::string::npos);
}

TEST(Control, ClearKeepsVariables) {
    DeckRunner r;
    EXPECT_EQ(r.run("variable a index 1\nthermo 7\nclear\nprint \"a=$a\"\n"), "a=1\n");
    EXPECT_NE(r.error("clear now\n").find("clear"), std::string::npos);
}

TEST(Control, Quit) {
    DeckRunner r;
    // lmp 2021 exits with status 0 and 3 and prints nothing after quit
    EXPECT_EQ(r.run("print a\nquit\nprint never\n"), "a\nQUIT 0\n");
    EXPECT_EQ(r.run("quit 3\n"), "QUIT 3\n");
    EXPECT_NE(r.error("quit x\n").find("'x'"), std::string::npos);
    // quit inside an if branch and inside an include ends everything
    r.write("q.in", "quit 2\n");
    EXPECT_EQ(r.run("if \"1\" then \"include ${dir}/q.in\" \"print never\"\nprint never\n"),
              "QUIT 2\n");
}

TEST(Control, QuitStatusIsTakenModulo256AsLammps) {
    DeckRunner r;
    // lmp 2021: `quit 300` exits with status 44 (the system keeps the low 8 bits), `quit -1` 255
    EXPECT_EQ(r.run("quit 300\n"), "QUIT 44\n");
    EXPECT_EQ(r.run("quit -1\n"), "QUIT 255\n");
}

} // namespace
} // namespace granula::test

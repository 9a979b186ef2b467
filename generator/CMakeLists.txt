# The compiler: lexer, parser, checker, IR, passes, emitters (library) and the facet CLI.

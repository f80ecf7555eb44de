"""Exchange: requirement documents to and from other tools (ReqIF, Excel) and safe rewrites."""

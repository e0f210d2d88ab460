pub mod taylor_green;
